# DEP paper environment 6, "Dynamic Field": drone_gazebo's robot_field_dynamic.world with the five
# people of launch/robot_field.launch. The launch file drives each person with field_motion.py:
# teleport to wp0, turn in place at 2 rad/s, walk at 0.8 m/s, and advance the waypoint index
# cyclically (wp0 -> ... -> wp(n-1) -> wp0), so a 2-point list goes back and forth and the 4-point
# list is a closed loop. That is `mode: loop` here (for 2 points loop and back_and_forth coincide).
# The script's turn-back reaction to the drone is not reproduced (behaviour: ignore, the default).
name: gazebo_field
description: "Paper env 6: Gazebo dynamic field (robot_field_dynamic.world), 5 walking people, 25.2 x 25.2 x 2.3 m"
# The field's triangles span [-12.43, -12.61, -1]..[12.77, 12.59, 2.3] (its base sits 1 m below
# the ground plane).
bounds: {min: [-12.5, -12.7, 0.0], max: [12.9, 12.7, 3.0]}
start: {position: [0.0, 0.0, 1.0], yaw_deg: 0}
geometry:
  - name: field
    gazebo_world:
      file: "${DEP_WORLDS_DIR}/worlds/drone_gazebo/robot_field_dynamic.world"
      model_paths: ["${DEP_WORLDS_DIR}/models"]
walkers:
  - model: person_walking
    waypoints: [[5, 5], [5, -6], [-2, -8], [-6, 6]]
    mode: loop
    speed_mps: 0.8
    turn_rate_radps: 2.0
  - model: person_walking1
    waypoints: [[-4, 4], [-1, -4]]
    mode: loop
    speed_mps: 0.8
    turn_rate_radps: 2.0
  - model: person_walking2
    waypoints: [[11, 5], [11, -8]]
    mode: loop
    speed_mps: 0.8
    turn_rate_radps: 2.0
  - model: person_walking3
    waypoints: [[-5, 10], [8, 10]]
    mode: loop
    speed_mps: 0.8
    turn_rate_radps: 2.0
  - model: person_walking4
    waypoints: [[-8, -11], [8, -11]]
    mode: loop
    speed_mps: 0.8
    turn_rate_radps: 2.0
