const phrases_dict = {
};
