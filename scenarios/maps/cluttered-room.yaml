# The cluttered room of the base and mobile-manipulator scenarios: 10 x 8 m, walls 1 m high, two
# partition walls and six boxes. Solid primitives in the world frame W (m); a scenario voxelizes
# them into its sensed OctoMap (world.map.primitives_file, docs/scenarios.md).
description: 10 x 8 m room, 1 m walls, two partitions, six boxes
primitives:
  - {name: south wall, shape: box, size: [10.2, 0.1, 1.0], position: [5.0, -0.05, 0.5]}
  - {name: north wall, shape: box, size: [10.2, 0.1, 1.0], position: [5.0, 8.05, 0.5]}
  - {name: west wall, shape: box, size: [0.1, 8.2, 1.0], position: [-0.05, 4.0, 0.5]}
  - {name: east wall, shape: box, size: [0.1, 8.2, 1.0], position: [10.05, 4.0, 0.5]}
  - {name: partition from the south, shape: box, size: [0.1, 5.5, 1.0], position: [3.0, 2.75, 0.5]}
  - {name: partition from the north, shape: box, size: [0.1, 5.5, 1.0], position: [6.5, 5.25, 0.5]}
  - {name: box 1, shape: box, size: [0.8, 0.8, 0.8], position: [4.6, 1.5, 0.4]}
  - {name: box 2, shape: box, size: [1.0, 0.6, 0.8], position: [5.0, 6.2, 0.4]}
  - {name: box 3, shape: box, size: [0.6, 1.2, 0.8], position: [8.2, 4.0, 0.4]}
  - {name: box 4, shape: box, size: [0.8, 0.8, 0.8], position: [1.8, 6.0, 0.4]}
  - {name: box 5, shape: box, size: [0.6, 0.6, 0.8], position: [8.6, 1.4, 0.4]}
  - {name: box 6, shape: box, size: [0.6, 1.0, 0.8], position: [1.5, 3.2, 0.4]}
