- id: articheck
  name: articheck
  description: Check changed URDF assets (static checks; no collision sweep).
  entry: articheck check --no-sweep
  language: rust
  files: \.urdf$
  types: [file]
