# dep_io: sources are added here as the component is implemented.
