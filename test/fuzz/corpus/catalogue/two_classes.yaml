classes:
  - name: chair
    extent: [0.5, 0.5, 0.9]
    yaw_symmetry: 1
    model: models/a.pcd
  - name: table
    extent: [1, 1, 0.7]
    yaw_symmetry: 4
    model: models/m.pcd
#PCD
VERSION .7
FIELDS x y z
SIZE 4 4 4
TYPE F F F
COUNT 1 1 1
WIDTH 2
HEIGHT 1
POINTS 2
DATA ascii
0 0 0
0.1 0.2 0.3
