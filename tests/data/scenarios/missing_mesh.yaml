# Test scenario with a mesh file that does not exist (a warning; an error with strict).
name: test_missing_mesh
bounds: {min: [-2, -2, 0], max: [2, 2, 2]}
start: {position: [0, 0, 1]}
geometry:
  - plane: {size: [4, 4]}
  - mesh: {file: no_such_statue.stl}
