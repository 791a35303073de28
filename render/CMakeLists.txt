# render: GL contexts, mesh renderer, camera (see DESIGN.md)
