'use strict';
const dict = {};
dict[0x957f] = "cháng,zhǎng"; /* 长 */
const phrases_dict = {
    "便宜": [["pián"], ["yí"]],
    "阿Ｑ": [["ā"], ["Ｑ"]],
    "朝阳": [["zhāo","cháo"], ["yáng"]],
    "长": [["cháng"]],
    "东西南北客": [["dōng"], ["xi"], ["nán"], ["běi"], ["kè"]]
};
function _classCallCheck(instance, Constructor) {}
