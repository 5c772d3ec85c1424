#include <iostream>
int main() { std::cout << "hot\n"; return 0; }
