/*
 * capture_stdout.h - for the unit tests of modules that print (the
 * monitors): capture what a routine writes on stdout into a buffer, and
 * show it in the test's output too.  POSIX (dup, dup2); define
 * _POSIX_C_SOURCE before any include.
 */
#ifndef CAPTURE_STDOUT_H
#define CAPTURE_STDOUT_H

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

static int capture_saved_fd = -1;

/* From now on stdout goes to capture_stdout.txt (in the test's folder). */
static void capture_start(void)
{
    fflush(stdout);
    capture_saved_fd = dup(1);
    int fd = open("capture_stdout.txt", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    close(fd);
}

/* stdout back; what was written since capture_start in buf (NUL-terminated). */
static void capture_end(char *buf, size_t cap)
{
    fflush(stdout);
    dup2(capture_saved_fd, 1);
    close(capture_saved_fd);
    FILE *in = fopen("capture_stdout.txt", "r");
    size_t n = in ? fread(buf, 1, cap - 1, in) : 0;
    if (in) fclose(in);
    buf[n] = 0;
    fputs(buf, stdout); /* shown in the test's output too */
}

#endif /* CAPTURE_STDOUT_H */
