#include <stdio.h>
int main(void) { puts("noffset (bootstrap)"); return 0; }
