%YAML:1.0
---
format: parvis-sim-sequence
version: 1
name: observer_moving
rate_hz: 30.
duration_s: 3.
observer_motion:
   vx: 500.
   vy: 0.
   yaw_rate: 1.5000000596046448e-01
motions:
   -
      object: ball
      kind: rolling
      velocity: [ 300., 900., 0. ]
      yaw_rate: 0.
      deceleration: 200.
      gravity: 9810.
      restitution: 6.0000002384185791e-01
      bounce_friction: 8.9999997615814209e-01
      min_bounce_speed: 500.
scene:
   format: parvis-sim-scene
   version: 1
   field:
      length: 18000.
      width: 12000.
      border: 1000.
      line_width: 125.
      centre_circle_radius: 2000.
      penalty_area_depth: 2250.
      penalty_area_width: 6500.
      goal_area_depth: 750.
      goal_area_width: 3500.
      lines: 1
      grass: [ 40, 140, 50 ]
      line: [ 235, 235, 235 ]
      floor: [ 120, 115, 110 ]
   light:
      direction: [ 3.0000001192092896e-01, 2.0000000298023224e-01, 1. ]
      ambient: 5.0000000000000000e-01
      background: [ 200, 205, 210 ]
   observer:
      x: 0.
      y: 0.
      heading: 0.
   camera_mount:
      x: 0.
      y: 0.
      height: 700.
      yaw: 0.
      pitch: 2.5999999046325684e-01
      roll: 0.
   objects:
      -
         type: ball
         name: ball
         centre: [ 3000., -800., 110. ]
         yaw: 0.
         size: [ 220., 220., 220. ]
         colour: [ 255, 110, 0 ]
         reflectivity: -1.
      -
         type: robot
         name: robot
         centre: [ 4000., 1200., 400. ]
         yaw: 5.0000000000000000e-01
         size: [ 520., 520., 800. ]
         colour: [ 0, 170, 220 ]
         reflectivity: -1.
