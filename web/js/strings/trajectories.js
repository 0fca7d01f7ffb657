// The sensor trajectories panel's words (js/ui/trajectories.js). Chinese and English, registered with ui/i18n.js
// registerStrings(); both tables hold the same keys (tests/web/strings.test.mjs).

export const en = {
  'traj.title': 'Sensor trajectories',
  'traj.estimated': 'estimated targets',
  'traj.estimatedNote': 'This speaker’s targets are engineering estimates, not measurements.',
  'traj.x': 'Forward (x, anterior): change since start, mm',
  'traj.z': 'Up (z, height): change since start, mm',
  'traj.chartLabel': '{axis} of {count} sensors over {seconds} s',
  'traj.toggle': 'Show or hide {sensor}',
  'traj.time': 'time (s)',
  'role.tongue_tip': 'tongue tip',
  'role.tongue_body': 'tongue body',
  'role.tongue_root': 'tongue back',
  'role.upper_lip': 'upper lip',
  'role.lower_lip': 'lower lip',
  'role.right_lip_corner': 'right lip corner',
  'role.left_lip_corner': 'left lip corner',
  'role.jaw': 'jaw',
};

export const zh = {
  'traj.title': '传感器轨迹',
  'traj.estimated': '估计目标',
  'traj.estimatedNote': '该发音人的目标位置是工程估计，不是实测数据。',
  'traj.x': '前后（x，向前）：相对起点的变化，毫米',
  'traj.z': '上下（z，向上）：相对起点的变化，毫米',
  'traj.chartLabel': '{count} 个传感器的{axis}，共 {seconds} 秒',
  'traj.toggle': '显示或隐藏{sensor}',
  'traj.time': '时间（秒）',
  'role.tongue_tip': '舌尖',
  'role.tongue_body': '舌面',
  'role.tongue_root': '舌根',
  'role.upper_lip': '上唇',
  'role.lower_lip': '下唇',
  'role.right_lip_corner': '右嘴角',
  'role.left_lip_corner': '左嘴角',
  'role.jaw': '下颌',
};
