const phrases_dict = {
    "长城": [["cháng"]],
    "东西": [["dōng"], ["xi"], ["xi"]],
    "便宜": [["pián yí"]],
};
