/* trike/export.h - what libtrike exports: what the public headers declare, and nothing else.
 *
 * The library is compiled with -fvisibility=hidden, and each public header puts its
 * declarations between TRIKE_API_BEGIN and TRIKE_API_END, which give them (and so the
 * functions they declare) default visibility. A function declared only in a private header
 * (one under lib/linalg, lib/lti, ...) stays inside the library. tests/exports.cmake checks that libtrike.so
 * exports exactly the functions lib/include/trike/ declares. */
#ifndef TRIKE_EXPORT_H
#define TRIKE_EXPORT_H

#if defined(__GNUC__) || defined(__clang__)
#define TRIKE_API_BEGIN _Pragma("GCC visibility push(default)")
#define TRIKE_API_END _Pragma("GCC visibility pop")
#else
#define TRIKE_API_BEGIN
#define TRIKE_API_END
#endif

#endif
