# app: prismcad and prismcad-train
