/*
 * fake_ctx.h - the library's unit tests' fake task: onika_fake.h (the
 * runtime's include folder, shipped for any module's test; its comment says
 * how to use it), and ONK_TEST_ROOT, the repository (a string, defined on
 * the command line), for the tests that read its robots.
 */
#ifndef FAKE_CTX_H
#define FAKE_CTX_H

#ifndef ONK_TEST_ROOT
#error "compile with -DONK_TEST_ROOT='\"/path/to/repo\"'"
#endif

#include "onika_fake.h"

#endif /* FAKE_CTX_H */
