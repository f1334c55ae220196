# A Kinova Jaco (dm_control's MJCF arm + three-finger hand; docs/BODY.md "Robots from model
# packages") on the generic machinery of the Adept and planar3 (pschema/body/generic.py): a grid
# over its base yaw, shoulder and elbow (§4.1: primitive movements on a joint grid), the wrist held,
# an overhead camera and Adept-style visual fields (§4.1.2), press / virtual grasp / release
# (§5.1.2). The model has no actuators and no effector marker: the spec adds a yellow marker
# between the fingers (marker.xml); joints are driven kinematically (no actuators are needed).
name: jaco
description: Kinova Jaco arm + hand (dm_control MJCF), overhead camera, visual fields; press, grasp, release
license: "Apache-2.0 (dm_control's Kinova Jaco model, from the dm-control package; not in this repository)"
source: "dm-control (PyPI) dm_control/third_party/kinova/jaco_arm.xml + jaco_hand.xml, https://github.com/google-deepmind/dm_control"
model:
  package: dm-control
  resource: dm_control/third_party/kinova/jaco_arm.xml
  attach:
    - {resource: dm_control/third_party/kinova/jaco_hand.xml, site: wristsite, prefix: hand/}
  # the base on the table top at the middle of its near edge
  mount: {site: robot_mount, pos: [0.0, 0.0, 0.0], euler_deg: [0, 0, 0]}
  add:
    - {to: hand/hand, file: marker.xml, pos: [0.0, 0.0, -0.16], local: true,
       why: "a yellow marker between the fingers for perception and the virtual grasp (§4.2.1): the model has none"}
params:
  yaw_step_deg: {default: 10.0, doc: base yaw grid step (degrees)}
  shoulder_step_deg: {default: 5.0, doc: shoulder grid step (degrees)}
  elbow_step_deg: {default: 5.0, doc: elbow grid step (degrees)}
  field_radius_px: {default: 10.0, doc: "visual field radius in pixels (§4.1.2)"}
  object_fields: {default: false, doc: also create a field where a block is seen outside every field}
  field_id_max: {default: 999, doc: "field ids are drawn without replacement from 1..max (§5.3.1)"}
  image_size: {default: [320, 240], doc: overhead camera image (pixels)}
  table_size: {default: [1.2, 0.9], doc: "table width (x, centred) and depth (y from the base), m"}
actions:
  grid:
    action: move
    joints:
      - {joint: joint_1, param: j1, limits_deg: [-130, -50], step_deg: $yaw_step_deg}
      - {joint: joint_2, param: j2, limits_deg: [110, 140], step_deg: $shoulder_step_deg}
      - {joint: joint_3, param: j3, limits_deg: [270, 330], step_deg: $elbow_step_deg}
    hold_deg: {joint_4: 0, joint_5: 0, joint_6: 0}
  workspace: {min_y: 0.12, min_z: 0.045, max_z: 0.058}  # the marker at a block's top: it touches
  gripper: {press: true, grasp: virtual, release: true}
perception:
  camera: overhead
  image_size: $image_size
  fields: {radius_px: $field_radius_px, id_max: $field_id_max, object_fields: $object_fields}
body:
  effector: {geom: grip_tip, id: hand, blob: yellow}
  touch: {within: 0.006, report: object}
  base: b_base
  rest_deg: {joint_1: 90, joint_2: 130, joint_3: 320}  # reaching back, out of the camera's view
  keep_out: [{x: 0.0, y: 0.0, r: 0.1}]
  min_y: 0.05
table:
  size: $table_size
  survey: {nudge_mm: 2, nudge_steps: 8, far_grid_mm: 40}
