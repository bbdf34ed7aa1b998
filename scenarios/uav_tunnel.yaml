# uav_simulator's tunnel_straight_dynamic_5.world (not a paper environment): a straight 50 m
# tunnel (8 m wide, 8 m high), closed by a wall at its far end, with boxes and five people walking
# back and forth at 0.5 m/s (obstaclePathPlugin paths). uav_simulator spawned the robot at 0 0 0.1.
name: uav_tunnel
description: "uav_simulator tunnel_straight_dynamic_5: 50 x 8 x 8 m tunnel, boxes, 5 walking people"
# The tunnel spans [-0.5, -4, 0]..[49.5, 4, 7.99]; its near end at x = -0.5 is open.
bounds: {min: [-0.5, -4.1, 0.0], max: [49.5, 4.1, 8.0]}
start: {position: [0.0, 0.0, 1.0], yaw_deg: 0}
geometry:
  - name: tunnel
    gazebo_world:
      file: "${DEP_WORLDS_DIR}/worlds/uav_simulator/tunnel/tunnel_straight_dynamic_5.world"
      model_paths: ["${DEP_WORLDS_DIR}/models"]
