# DEP paper environment 1, "Cafe (Small)": drone_gazebo's cafe.world, static (its three <actor>
# people are commented out in the world file). The paper's start pose is 0.3 6 1.
name: gazebo_cafe
description: "Paper env 1: Gazebo cafe (drone_gazebo cafe.world), static, 10.2 x 24.4 x 2.9 m"
# The cafe's triangles span [-5.09, -12.20, 0]..[5.09, 12.20, 2.87]; the 100 x 100 m ground plane
# lies outside the bounds except under the cafe.
bounds: {min: [-5.2, -12.3, 0.0], max: [5.2, 12.3, 3.0]}
start: {position: [0.3, 6.0, 1.0], yaw_deg: 0}
geometry:
  - name: cafe
    gazebo_world:
      file: "${DEP_WORLDS_DIR}/worlds/drone_gazebo/cafe.world"
      model_paths: ["${DEP_WORLDS_DIR}/models"]
