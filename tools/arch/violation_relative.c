/* A tool that reaches into a level with a relative include, built only by
 * the boundary check's own test (tools/arch/boundaries.cmake). */
#include "../../plant/plant.h"
int main(void) { return 0; }
