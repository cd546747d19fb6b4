#include <cstdio>
int main() { std::puts("paraquad (under construction)"); return 0; }
