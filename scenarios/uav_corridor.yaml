# uav_simulator's corridor_dynamic_9.world (not a paper environment): a 41 x 5 m corridor with
# walls 2.5 m high, ten boxes and nine people walking back and forth at 0.5 m/s (their paths come
# from the world's obstaclePathPlugin parameters). uav_simulator spawned the robot at 0 0 0.1.
name: uav_corridor
description: "uav_simulator corridor_dynamic_9: 41 x 5 x 2.5 m corridor, boxes, 9 walking people"
# Walls span [-0.58, -2.58, 0]..[40.58, 2.58, 2.5] (with the world's <state> poses).
bounds: {min: [-0.6, -2.6, 0.0], max: [40.6, 2.6, 2.5]}
start: {position: [0.0, 0.0, 1.0], yaw_deg: 0}
geometry:
  - name: corridor
    gazebo_world:
      file: "${DEP_WORLDS_DIR}/worlds/uav_simulator/corridor/corridor_dynamic_9.world"
      model_paths: ["${DEP_WORLDS_DIR}/models"]
