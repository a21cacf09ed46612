// Compiled into the consumer of an installed kspin: every header that kspin/kspin.hpp includes
// was installed and compiles on its own include path.
#include <kspin/kspin.hpp>
