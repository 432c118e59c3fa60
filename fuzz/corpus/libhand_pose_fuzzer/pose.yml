%YAML:1.0
rotation: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
hand_joints:
   finger1joint1: [ 0.1, 0., 0. ]
   finger5joint2: [ 0., -0.2, 0.3 ]
