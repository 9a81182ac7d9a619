%YAML:1.0
---
for?at: parvis-sim-scene
version: 1
observer: { x: 0, y: 0, heading: 0, altitude: 3 }
camera_mount: { : 0x, y: 0, height: 700, yaw: 0, pitch: 0.3, roll: 0 }
objects:
  - { type: ball, centre: [1000, 0, 110], colour: [255, 100, 0:] }
  - { type: robot, name: opponent, centre: [2000, 500, 400], yaw: 1, colour: [20!!!!!!!!!!!!!!!!!!!!!, 20, 20] }
