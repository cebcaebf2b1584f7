/* A tool that breaks a boundary on purpose, built only by the boundary
 * check's own test (tools/arch/boundaries.cmake): never part of a build. */
int main(void) { return 0; }
