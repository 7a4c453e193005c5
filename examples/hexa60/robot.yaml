closed_loop:
- [rod_tip_1, platform_anchor_1]
- [rod_tip_2, platform_anchor_2]
- [rod_tip_3, platform_anchor_3]
- [rod_tip_4, platform_anchor_4]
- [rod_tip_5, platform_anchor_5]
- [rod_tip_6, platform_anchor_6]
type: [3d, 3d, 3d, 3d, 3d, 3d]
name_mot: [motor_1, motor_2, motor_3, motor_4, motor_5, motor_6]
