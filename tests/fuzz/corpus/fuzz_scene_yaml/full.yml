%YAML:1.0
---
format: parvis-sim-scene
version: 1
field:
   length: 18000
   width: 12000
   border: 1000
   line_width: 125
   centre_circle_radius: 2000
   penalty_area_depth: 2250
   penalty_area_width: 6500
   goal_area_depth: 750
   goal_area_width: 3500
   lines: 1
   grass: [ 40, 140, 50 ]
   line: [ 235, 235, 235 ]
   floor: [ 120, 115, 110 ]
light:
   direction: [ 3.0000001e-01, 2.0000000e-01, 1. ]
   ambient: 5.0000000e-01
   background: [ 200, 205, 210 ]
observer: { x: -3000, y: 500, heading: 0.2 }
camera_mount: { x: 100, y: 0, height: 700, yaw: 0, pitch: 0.26, roll: 0 }
objects:
   - { type: ball, centre: [ 1500., 0., 110. ], yaw: 0., size: [ 220., 220., 220. ], colour: [ 255, 110, 0 ], reflectivity: -1. }
   - { type: person, name: referee, centre: [ 4000., -1500., 900. ], colour: [ 40, 60, 170 ] }
   - { type: clutter, name: desk, centre: [ 9000., 6000., 400. ], yaw: 0.5, size: [ 1600., 800., 800. ], colour: [ 90, 60, 30 ], reflectivity: 0.3 }
