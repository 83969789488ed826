classes:
  - {name: box, extent: [0.2, 0.2, 0.2], yaw_symmetry: 0, model: models/a.pcd}
