# dep_sim: sources are added here as the component is implemented.
