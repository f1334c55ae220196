# The simplified iCub (thesis §4.2, §5.1.2, appendix A.3; docs/BODY.md), as data over the gaze
# machinery (pschema/body/gaze.py): objects are located in gaze coordinates learnt by
# sensorimotor babbling, the actions are one reach per learnt reach field plus press, grasp and
# release, a second eye gives the stereo reachable flag, a short-term memory keeps unseen
# objects a while. The code hooks are the SMC learner (pschema/body/smc.py learn()) and its arm
# IK (pschema/body/icub.py ik()).
name: icub
description: humanoid reaching in gaze coordinates learnt by babbling; press, grasp, release; stereo
thesis: "§4.2"
params:
  gaze_step_deg: {default: 8.0, doc: gaze-field grid step (reach fields are centred on it)}
  gaze_az_limits_deg: {default: [-40.0, 24.0], doc: gaze grid pan range (degrees)}
  gaze_el_limits_deg: {default: [-72.0, -32.0], doc: gaze grid tilt range (degrees)}
  depth: {default: false, doc: "stereo-disparity reachability flag on objects (§5.3)"}
  forget_after: {default: 1.0, doc: "short-term memory of unseen objects, sim seconds (§3.2.3)"}
  image_size: {default: [160, 120], doc: per eye (pixels)}
  table_size: {default: [1.2, 1.3], doc: table width (x) and depth (y) in m}
  objects: {default: [blue, red, green], doc: "blocks in the scene (of blue, red, green, orange, purple)"}
  start_poses: {default: {}, doc: "object -> [x, y] on the table at reset; others start off the table"}
  babble_samples: {default: 1500, doc: "SMC arm babbling samples (appendix A.3)"}
  smc_seed: {default: 0, doc: "seed of the SMC babbling of a body developed before the run (no babble stages); babble stages draw from the run seed unless a curriculum sets smc_seed"}
  reach_seen: {default: true, doc: "a reach goes above the block seen in its gaze cell (§4.2.3); false: to the learnt cell centre"}
  motion_steps: {default: 10, doc: "physics steps per motion (5 ms each, §4.3)"}
  place_seen_whole: {default: true, doc: "a continuous place (at: random_place) only where the eyes see the block whole, not cut by an image border (the babbling's rule, issue 23); false: its centre in view is enough"}
actions:
  # §4.2.3: reaches "as close as possible to an object along a given gaze direction"; the hand
  # (radius 12 mm) hovers 3 mm above a block; carrying, it is raised one block height + 3 mm
  reach: {action: reach, joints: [shoulder_yaw, shoulder_pitch, elbow], hand_radius: 0.012,
          hover_gap: 0.003, lift_gap: 0.003, ik: "pschema.body.icub:ik"}
  gripper: {press: true, grasp: virtual, release: true}
perception:
  camera: left_eye
  image_size: $image_size
  gaze:
    learner: "pschema.body.smc:learn"  # eye -> head -> arm babbling, constraints lifted in turn
    maps: "pschema.body.smc:SMC"
    seed: $smc_seed
    joints: [head_pan, head_tilt, eye_pan, eye_tilt]  # rest gaze on the head, eyes centred
    step_deg: $gaze_step_deg
    az_limits_deg: $gaze_az_limits_deg
    el_limits_deg: $gaze_el_limits_deg
    joint_groups: {elbow: [elbow]}  # a babble stage not lifting "elbow" holds it bent (A.3)
  stereo: {camera: right_eye, reachable: $depth}
  memory: {forget_after: $forget_after}
body:
  effector: {geom: hand_geom, body: hand, id: hand, blob: yellow}
  touch: {within: 0.006, report: object}
  base: upper_arm  # the shoulder: the centre of reach
  reach: {along: [forearm, hand], fraction: 0.97}
  # lowered at the side (-1.3 rad), out of both eyes' view (§5.1.2)
  rest_deg: {shoulder_yaw: 0, shoulder_pitch: -74.48451336700703, elbow: 0}
  min_y: 0.06
  keep_out_boxes: [{x0: 0.0, half_x: 0.12, max_y: 0.1}]
  inside: its torso
table:
  size: $table_size
