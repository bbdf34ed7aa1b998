# dep_map: sources are added here as the component is implemented.
