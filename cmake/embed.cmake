# cmake -DIN=file.yaml -DOUT=file.c -P embed.cmake: writes the text of IN as a C string.
file(READ ${IN} hex HEX)
string(LENGTH "${hex}" n)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
file(WRITE ${OUT} "/* Generated from ${IN} by cmake/embed.cmake; do not edit. */\n"
                  "#include \"trike/model.h\"\n"
                  "static const char trike_default_text_[] = {${bytes}0x00};\n"
                  "const char *trike_model_default_text(void) { return trike_default_text_; }\n")
