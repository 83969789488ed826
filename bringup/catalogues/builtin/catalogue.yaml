# Object catalogue: classes in class-id order. extent: full bounding-box size x y z,
# metres; yaw_symmetry: order about the object's z (0 continuous, 1 none, 2, 4, ...);
# model: PCD file of surface points in the object frame (bounding-box centre, z up).
classes:
  - name: chair
    extent: [0.5, 0.5, 0.9]
    yaw_symmetry: 1
    model: models/chair.pcd
  - name: table
    extent: [1.2, 0.8, 0.75]
    yaw_symmetry: 2
    model: models/table.pcd
  - name: bin
    extent: [0.4, 0.4, 0.6]
    yaw_symmetry: 0
    model: models/bin.pcd
  - name: box
    extent: [0.6, 0.4, 0.4]
    yaw_symmetry: 2
    model: models/box.pcd
  - name: cabinet
    extent: [0.8, 0.4, 1.2]
    yaw_symmetry: 2
    model: models/cabinet.pcd
