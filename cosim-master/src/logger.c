/* The fmi2 logger of cosim-master: the FMU's variadic call (env, instance, status, category,
 * format, ...) formatted with vsnprintf, as the FMU wrote it, then handed to the Rust sink
 * named in the component environment. Rust cannot define a C variadic function on stable, so
 * these few lines are C (built by build.rs with the cc crate, -Wall -Wextra -Werror). */

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

/* The component environment the master gives every instance: its first field is the sink
 * that keeps one formatted message (the Rust `Log` of src/fmi2.rs, #[repr(C)]). */
typedef struct {
    void (*sink)(void *env, int status, const char *category, const char *message);
} cosim_log_env;

void cosim_master_logger(void *env, const char *instance, int status, const char *category,
                         const char *format, ...) {
    char small[512];
    char *text = small;
    int n;
    va_list ap;
    (void)instance;
    if (env == NULL) return;
    if (format == NULL) format = "";
    va_start(ap, format);
    n = vsnprintf(small, sizeof small, format, ap);
    va_end(ap);
    if (n < 0) {
        text = NULL; /* an encoding error: the format as written */
    } else if ((size_t)n >= sizeof small) {
        char *big = (char *)malloc((size_t)n + 1);
        if (big != NULL) {
            va_start(ap, format);
            vsnprintf(big, (size_t)n + 1, format, ap);
            va_end(ap);
            text = big;
        } /* else: the first sizeof small - 1 bytes */
    }
    ((cosim_log_env *)env)->sink(env, status, category, text != NULL ? text : format);
    if (text != NULL && text != small) free(text);
}
