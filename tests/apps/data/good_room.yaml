# A 6 x 4 m room with a pillar, used by the CLI tests.
name: cli_room
description: closed room for CLI tests
bounds: {min: [-3, -2, 0], max: [3, 2, 2.6]}
start: {position: [-1.5, -1.0, 1.0], yaw_deg: 0}
geometry:
  - box: {size: [6.4, 4.4, 0.1], pose: {position: [0, 0, -0.05]}}
  - box: {size: [6.4, 4.4, 0.1], pose: {position: [0, 0, 2.65]}}
  - box: {size: [0.1, 4.4, 2.7], pose: {position: [-3.05, 0, 1.3]}}
  - box: {size: [0.1, 4.4, 2.7], pose: {position: [3.05, 0, 1.3]}}
  - box: {size: [6.4, 0.1, 2.7], pose: {position: [0, -2.05, 1.3]}}
  - box: {size: [6.4, 0.1, 2.7], pose: {position: [0, 2.05, 1.3]}}
  - cylinder: {radius: 0.25, length: 2.6, pose: {position: [1.0, 0.5, 1.3]}}
walkers:
  - name: p1
    waypoints: [[-2, 1.2], [2, 1.2]]
    speed_mps: 0.5
