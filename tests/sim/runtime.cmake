# test_sim_runtime: ray casting, camera, vehicle, walkers, ground truth, simulator.
