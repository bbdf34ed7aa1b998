name: empty_world
bounds: {min: [-3, -2, 0], max: [3, 2, 2.6]}
start: {position: [0, 0, 1]}
geometry: []
