%YAML:1.0
---
# Required: format, version, rate_hz (0 < r <= 1000), duration_s (0 < d <= 600), motions (may be
# empty: []) and scene. Optional: name, observer_motion (each of its keys optional, 0).
format: parvis-sim-sequence
version: 1
name: lob
rate_hz: 30
duration_s: 3
observer_motion: { vx: 0, vy: 0, yaw_rate: 0 }
# A motion needs object (a scene object's name), kind (linear, rolling or ballistic) and velocity
# (mm/s at t = 0); the physics keys are optional and default to the values of Motion.
motions:
  - { object: ball, kind: ballistic, velocity: [600, -1000, 4179], yaw_rate: 0, deceleration: 400,
      gravity: 9810, restitution: 0.45, bounce_friction: 0.9, min_bounce_speed: 500 }
# The scene format of simulator.md, every rule of it.
scene:
  format: parvis-sim-scene
  version: 1
  observer: { x: 0, y: 0, heading: 0 }
  camera_mount: { x: 0, y: 0, height: 700, yaw: 0, pitch: 0.26, roll: 0 }
  objects:
    - { type: ball, name: ball, centre: [2500, 1300, 110], colour: [255, 110, 0] }
