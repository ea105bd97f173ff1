/* lti/tmpfile.h - an unlinked temporary file, for data spilled out of memory (a sweep's points,
 * a long table's rows) so that memory does not grow with a run's length. */
#ifndef TRIKE_LTI_TMPFILE_H
#define TRIKE_LTI_TMPFILE_H

/* The directory: $TMPDIR when set and not empty, else /tmp. */
const char *trike_tmpdir(void);
/* A new file in trike_tmpdir(), open for reading and writing (O_CLOEXEC) and already
 * unlinked, so that it goes away with its descriptor; -1 (errno set) when it cannot be made. */
int trike_tmpfile_fd(void);

#endif
