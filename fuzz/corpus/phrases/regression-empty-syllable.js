const phrases_dict = {
    "东西": [[""], ["xi"]],
};
