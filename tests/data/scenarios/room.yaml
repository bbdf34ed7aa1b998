# Test scenario using every field of docs/scenario-format.md (tests/io/test_scenario_loader.cc).
name: test_room
description: "A 10 x 8 x 3 m room with furniture, a mesh and two walkers"
bounds: {min: [-5, -4, 0], max: [5, 4, 3]}
start: {position: [-3, -2, 1], yaw_deg: 90}
map_resolution_m: 0.25
geometry:
  - name: floor
    plane: {size: [10, 8]}
  - box: {size: [10, 0.2, 3], pose: {position: [0, 4, 1.5]}}
  - box: {size: [10, 0.2, 3], pose: {position: [0, -4, 1.5]}}
  - box: {size: [0.2, 8, 3], pose: {position: [5, 0, 1.5]}}
  - box: {size: [0.2, 8, 3], pose: {position: [-5, 0, 1.5]}}
  - name: pillar
    cylinder: {radius: 0.3, length: 3, pose: {position: [2, 2, 1.5]}}
  - sphere: {radius: 0.5, pose: {position: [-2, 2, 0.5]}}
  - name: rotated
    box: {size: [2, 1, 1], pose: {position: [0, 0, 0.5], rpy_deg: [0, 0, 90]}}
  - name: tetra
    mesh: {file: ../meshes/tetra.obj, scale: [2, 2, 2], pose: {position: [3, -3, 0]}}
  - mesh: {file: "${SCENARIO_DIR}/../meshes/tetra.stl", pose: {position: [-4, -3.5, 0], rpy_deg: [0, 0, 0]}}
walkers:
  - name: w1
    waypoints: [[-1, -3], [1, -3], [1, -1]]
    mode: loop
    speed_mps: 0.6
    turn_rate_radps: 1.5
    size: [0.4, 0.4, 1.7]
    behaviour: yield
    yield_radius_m: 1.5
    start_delay_s: 2
  - name: w2
    waypoints: [[3, 1, 0], [3, 3, 0]]
robot: {size: [0.5, 0.5, 0.2], max_speed_mps: 0.5, max_yaw_rate_radps: 1.0,
        max_accel_mps2: 0.8, max_yaw_accel_radps2: 2.0}
sensor: {preset: paper, range_m: 5, noise_stddev_m: 0.01, mount_offset_m: [0.1, 0, 0],
         hfov_deg: 90, width_px: 320}
