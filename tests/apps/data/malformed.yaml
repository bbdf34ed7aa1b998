name: broken
bounds: {min: [-3, -2, 0], max: [3, 2, 2.6]
start: {position: [0, 0, 1]}
