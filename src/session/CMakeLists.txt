# dep_session: sources are added here as the component is implemented.
