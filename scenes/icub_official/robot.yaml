# The official iCub (thesis §4.2; docs/BODY.md "Robots from model packages"): icub-models'
# iCubGazeboV2_7 URDF — its real kinematics (legs, torso 3, neck 3, arms 7 each) — mounted behind
# the table and driven by the gaze machinery of our simplified iCub (pschema/body/gaze.py).
# The URDF has no eye joints, cameras, fingers or actuators: the spec adds the eyes (pan/tilt,
# two cameras, eyes.xml) on its head and a yellow hand marker (hand.xml) for perception and the
# virtual grasp (§4.2.1); the joints are driven kinematically (no actuators are needed).
# Reaches use the right arm's shoulder pitch/roll/yaw and elbow (the wrist held straight).
name: icub_official
description: the official iCub (icub-models URDF) reaching in gaze coordinates; press, grasp, release; stereo
thesis: "§4.2"
license: "CC-BY-SA-4.0 (the iCub model, from the icub-models package; not in this repository)"
source: "icub-models (PyPI) share/iCub/robots/iCubGazeboV2_7/model.urdf, https://github.com/robotology/icub-models"
model:
  package: icub-models
  resource: share/iCub/robots/iCubGazeboV2_7/model.urdf
  mesh_dir: ../../meshes/simmechanics
  # Set up as a person sets a real iCub at a table (docs/BODY.md "icub_official"): standing
  # behind the table's near edge, facing it (the root's -x forward), its waist (root_link) 10 cm
  # above the table top and 7 cm behind the edge, so the pelvis (5.6-6.2 cm in front of the
  # root) clears the edge; the table top then lies at about its forearms' height
  mount: {site: robot_mount, pos: [0.0, -0.07, 0.1], euler_deg: [0, 0, -90]}
  # leaning towards the table, as the iCub sits at one for table-top work: the torso pitched
  # 20 deg forward (its range is -20..70 deg); upright, its 0.35 m arm reaches a strip of table
  # the eyes see only at the bottom of the image
  posture: {torso_pitch: 20}
  add:
    - {to: head, file: eyes.xml, pos: [0.0, 0.07, 0.05],
       why: "eye pan/tilt joints and two cameras, 68 mm apart (§4.2.1): the URDF has none"}
    - {to: r_hand, file: hand.xml, pos: [0.0, 0.0, -0.05],
       why: "a yellow hand marker for perception and the virtual grasp (§4.2.1): the URDF has no fingers"}
params:
  gaze_step_deg: {default: 8.0, doc: gaze-field grid step (reach fields are centred on it)}
  gaze_az_limits_deg: {default: [-72.0, 24.0], doc: gaze grid pan range (degrees)}
  gaze_el_limits_deg: {default: [-80.0, -8.0], doc: "gaze grid tilt range (degrees): what the left eye sees at rest (neck -40 deg, the camera's 80 deg field of view)"}
  depth: {default: false, doc: "stereo-disparity reachability flag on objects (§5.3)"}
  forget_after: {default: 1.0, doc: "short-term memory of unseen objects, sim seconds (§3.2.3)"}
  image_size: {default: [160, 120], doc: per eye (pixels)}
  table_size: {default: [1.2, 1.3], doc: table width (x) and depth (y) in m}
  objects: {default: [blue, red, green], doc: "blocks in the scene (of blue, red, green, orange, purple)"}
  start_poses: {default: {}, doc: "object -> [x, y] on the table at reset; others start off the table"}
  babble_samples: {default: 1500, doc: "SMC arm babbling samples (appendix A.3)"}
  smc_seed: {default: 0, doc: "seed of the SMC babbling: the reach repertoire is the robot's, not the run's"}
  motion_steps: {default: 10, doc: "physics steps per motion (5 ms each, §4.3)"}
  place_seen_whole: {default: true, doc: "a continuous place (at: random_place) only where the eyes see the block whole, not cut by an image border (the babbling's rule, issue 23); false: its centre in view is enough"}
actions:
  reach: {action: reach, joints: [r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow],
          hand_radius: 0.012, hover_gap: 0.003, lift_gap: 0.003, ik: "pschema.body.icub:ik"}
  gripper: {press: true, grasp: virtual, release: true}
perception:
  camera: left_eye
  image_size: $image_size
  gaze:
    learner: "pschema.body.smc:learn"
    maps: "pschema.body.smc:SMC"
    seed: $smc_seed
    joints: [neck_yaw, neck_pitch, eye_pan, eye_tilt]
    # the neck pitches down to its limit (-40 deg); the eyes do the rest of the looking down
    rest_deg: [0.0, -40.0]
    step_deg: $gaze_step_deg
    az_limits_deg: $gaze_az_limits_deg
    el_limits_deg: $gaze_el_limits_deg
    joint_groups: {elbow: [r_elbow], torso: [torso_yaw, torso_pitch]}
    babble_range: limits  # the head babbles within the neck's real limits (pitch -40..22 deg)
    # arm babbling near the last babble whose hand was seen, every other babble: uniform over
    # its wide joint ranges the hand is unseen in ~78 % of babbles and some gaze cells are seen
    # once in 10 000, so the reach map never stops growing (docs/BODY.md "icub_official")
    arm_babble: around_seen
    # no reach within reach where the arm cannot raise the hand a block's height above it: nearest
    # its body the elbow is at its 106 deg limit, and a block carried there was pushed, not lifted
    reach_raised: true
    # holding, the hand and the block it holds are perceived in the gaze field of the reach the
    # arm made (the SMC's gaze/reach space, §4.2.2; Fig. 5.44): its eyes, 0.29 m over the table,
    # see a block held over another up to 4.9 deg (half a cell) further, or not at all
    held_seen_at: reach_field
  stereo: {camera: right_eye, reachable: $depth}
  memory: {forget_after: $forget_after}
body:
  effector: {geom: hand_geom, body: hand_marker, id: hand, blob: yellow}
  touch: {within: 0.006, report: object}
  base: r_shoulder_1
  reach: {along: [r_upper_arm, r_elbow_1, r_forearm, r_wrist_1, r_hand, hand_marker], fraction: 0.97}
  # the arm down at the side, out of both eyes' view (§5.1.2)
  rest_deg: {r_shoulder_pitch: 0, r_shoulder_roll: 10, r_shoulder_yaw: 0, r_elbow: 15}
  min_y: 0.03  # the robot stands behind the table: nothing of it on the table top but the hand
  inside: its torso
table:
  size: $table_size
