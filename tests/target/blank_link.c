/*
 * blank_link.c - the loop core, lib/ and the blank port linked into one image for the preset's
 * CPU, with newlib-nano's start-up code and its nosys stubs: they need nothing else from a
 * target (the image is not run; its map and size are in the build tree).
 */
#include "eps/eps_loop.h"
#include "eps_port_blank.h"

static eps_blank_port_t can;
static eps_port_t port;
static eps_loop_t loop;

int main(void)
{
    eps_config_t cfg;
    eps_loop_config_default(&cfg);
    eps_blank_init(&can, &port);
    if (eps_loop_init(&loop, &cfg, &port) != EPS_OK) {
        return 1;
    }
    for (;;) {
        eps_loop_tick(&loop); /* on a target: once per cfg.period_us */
    }
}
