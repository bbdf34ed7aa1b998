# uav_simulator's floorplan2_dynamic_5.world (not a paper environment): a 20 x 20 m floor plan with
# walls 2.5 m high and five people walking back and forth at 0.5 m/s (obstaclePathPlugin paths).
# uav_simulator spawned the robot at 0 0 0.1.
name: uav_floorplan2
description: "uav_simulator floorplan2_dynamic_5: 20 x 20 x 2.5 m rooms, 5 walking people"
# Walls span [-10.08, -10.08, 0]..[10.08, 10.08, 2.5] (with the world's <state> poses).
bounds: {min: [-10.1, -10.1, 0.0], max: [10.1, 10.1, 2.5]}
start: {position: [0.0, 0.0, 1.0], yaw_deg: 0}
geometry:
  - name: floorplan2
    gazebo_world:
      file: "${DEP_WORLDS_DIR}/worlds/uav_simulator/floorplan2/floorplan2_dynamic_5.world"
      model_paths: ["${DEP_WORLDS_DIR}/models"]
