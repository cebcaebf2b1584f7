/* The one source of the installed shared libraries (libfiras_model.so,
 * libfiras_lcmtypes.so), which are their static archives linked whole
 * (model/CMakeLists.txt says why): CMake needs a target to have a source. */
typedef int firas_whole_archive_t;
