const phrases_dict = {
    "便宜": [],
};
