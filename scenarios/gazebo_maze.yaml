# DEP paper environment 2, "Maze (Medium)": drone_gazebo's maze_closed.world (the maze mesh at
# scale 0.1 plus 7 NIST wall panels closing its openings), static. The paper's start is 11 0 1.
name: gazebo_maze
description: "Paper env 2: Gazebo maze (drone_gazebo maze_closed.world), static, 20.7 x 18.2 x 2.6 m"
# The maze's triangles span [-6.90, -16.58, 0]..[13.80, 1.66, 2.65].
bounds: {min: [-7.0, -16.7, 0.0], max: [13.9, 1.8, 3.0]}
start: {position: [11.0, 0.0, 1.0], yaw_deg: 0}
geometry:
  - name: maze
    gazebo_world:
      file: "${DEP_WORLDS_DIR}/worlds/drone_gazebo/maze_closed.world"
      model_paths: ["${DEP_WORLDS_DIR}/models"]
