/*
 * tl_xclose WINDOW: ask an X window to close as a window manager does when
 * the user clicks its close button (a WM_DELETE_WINDOW client message), for
 * gui_label.sh: Xvfb runs no window manager, and xdotool can only destroy
 * a window (windowclose) or kill its client.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <xcb/xcb.h>

static xcb_atom_t atom(xcb_connection_t *c, const char *name)
{
    xcb_intern_atom_reply_t *r =
        xcb_intern_atom_reply(c, xcb_intern_atom(c, 0, (uint16_t)strlen(name), name), NULL);
    xcb_atom_t a = r ? r->atom : 0;
    free(r);
    return a;
}

int main(int argc, char **argv)
{
    xcb_connection_t *c;
    xcb_client_message_event_t ev;
    char *end;
    unsigned long w;
    if (argc != 2 || (w = strtoul(argv[1], &end, 0)) == 0 || *end) {
        fprintf(stderr, "usage: tl_xclose WINDOW_ID\n");
        return 2;
    }
    c = xcb_connect(NULL, NULL);
    if (xcb_connection_has_error(c)) {
        fprintf(stderr, "tl_xclose: cannot connect to the X display\n");
        return 1;
    }
    memset(&ev, 0, sizeof ev);
    ev.response_type = XCB_CLIENT_MESSAGE;
    ev.format = 32;
    ev.window = (xcb_window_t)w;
    ev.type = atom(c, "WM_PROTOCOLS");
    ev.data.data32[0] = atom(c, "WM_DELETE_WINDOW");
    ev.data.data32[1] = XCB_CURRENT_TIME;
    xcb_send_event(c, 0, (xcb_window_t)w, XCB_EVENT_MASK_NO_EVENT, (const char *)&ev);
    xcb_flush(c);
    xcb_disconnect(c);
    return 0;
}
