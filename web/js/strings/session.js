// The session's words (js/ui/session.js): the session bar, the roles, a request that failed. Chinese and English, registered with ui/i18n.js
// registerStrings(); both tables hold the same keys (tests/web/strings.test.mjs).

export const en = {
  'session.signedInAs': 'Signed in as {name} ({role})',
  'session.signOut': 'Sign out',
  'session.bar': 'Account',
  'role.admin': 'administrator',
  'role.teacher': 'teacher',
  'role.rater': 'rater',
  'role.child': 'child',
  'session.network': 'The server cannot be reached: {detail}',
  'session.unexpected': 'The server answered {status}: {detail}',
};

export const zh = {
  'session.signedInAs': '已登录：{name}（{role}）',
  'session.signOut': '退出登录',
  'session.bar': '账户',
  'role.admin': '管理员',
  'role.teacher': '教师',
  'role.rater': '评分员',
  'role.child': '儿童',
  'session.network': '无法连接服务器：{detail}',
  'session.unexpected': '服务器返回 {status}：{detail}',
};
