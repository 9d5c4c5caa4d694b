/* Fixture: a shared object without nof_plugin_entry; the host must refuse it by name. */
#include <noffset/abi.h>

NOF_EXPORT int not_a_plugin(void);
NOF_EXPORT int not_a_plugin(void) { return 42; }
