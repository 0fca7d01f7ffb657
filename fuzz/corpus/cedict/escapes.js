export default {"\u884c\u4e1a":{"hang2 ye4":[[1],[]]},"\ud840\udc00\u4e00":{"he1 yi1":[[2,3],[4]]},"a\"b\\c":{"x":[[5],[]]}};
