# ui: Dear ImGui panels
