# Test scenario around tests/data/worlds/basic.world, shifted by +100 m in x: walker binding by
# model name, overrides, the world's own paths and a person left standing.
name: test_gazebo_basic
bounds: {min: [90, -15, -2], max: [115, 10, 6]}
start: {position: [103, 0, 3]}
geometry:
  - gazebo_world:
      file: ../worlds/basic.world
      model_paths: [../worlds/models]
      pose: {position: [100, 0, 0]}
walkers:
  - model: person_standing
    waypoints: [[103, 3], [106, 3]]
  - model: walker_x_0.4_0.6_1.7
    name: renamed_walker
    speed_mps: 0.3
