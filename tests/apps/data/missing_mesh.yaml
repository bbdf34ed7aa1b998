name: missing_mesh
bounds: {min: [-3, -2, 0], max: [3, 2, 2.6]}
start: {position: [0, 0, 1]}
geometry:
  - box: {size: [1, 1, 1], pose: {position: [2, 1, 0.5]}}
  - mesh: {file: no_such_mesh.dae}
