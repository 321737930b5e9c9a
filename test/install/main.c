/* An outside program using the installed core: a static state, the default
 * config, tl_init, and the size of the state (the memory it costs). */
#include <stdio.h>

#include <travlearn/core.h>

static tl_state_t state;   /* static: the core needs no heap */

int main(void)
{
    tl_config_t cfg;
    int rc;

    tl_config_default(&cfg);
    rc = tl_init(&state, &cfg);
    if (rc != TL_OK) {
        fprintf(stderr, "tl_consumer: tl_init failed: %s (%d)\n", tl_strerror(rc), rc);
        return 1;
    }
    printf("travlearn %s: sizeof(tl_state_t) = %lu bytes (budget %lu)\n", TL_VERSION_STRING,
           (unsigned long)sizeof(tl_state_t), (unsigned long)TL_STATE_BUDGET_BYTES);
    return 0;
}
