/* SPDX-License-Identifier: MIT */
/* rasterd: command line, socket setup, and the run of the server. */
#include <errno.h>
#include <getopt.h>
#include <grp.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "access.h"
#include "backend.h"
#include "gpio.h"
#include "gpio_spec.h"
#include "listener.h"
#include "log.h"
#include "proto.h"
#include "panel.h"
#include "server.h"
#include "systemd.h"
#include "workers.h"
#include "text.h"

/* The GPIO lines' library, when this build has it (daemon.mk: HAVE_GPIOD). */
#ifdef HAVE_GPIOD
static const struct gpio_ops *const gpio_ops = &gpio_libgpiod;
#else
static const struct gpio_ops *const gpio_ops = NULL;
#endif

#define DEFAULT_SOCKET "/run/rasterd/rasterd.sock"
#define DEFAULT_SOCKET_MODE 0660
#define DEFAULT_MAX_CLIENTS 32u
#define MAX_MAX_CLIENTS 1024u
#define DEFAULT_HELLO_TIMEOUT_MS 3000u
#define MIN_HELLO_TIMEOUT_MS 100u
#define MAX_HELLO_TIMEOUT_MS 60000u
/* CPU time a request's bands may take: past the cost model's 10 s, a ceiling for what it misses. */
#define DEFAULT_MAX_DRAW_MS 12000u
#define MIN_MAX_DRAW_MS 100u
#define MAX_MAX_DRAW_MS 600000u
/* Threads drawing stripes and composing: by default the online CPUs, at most this many. */
#define DEFAULT_THREADS_CAP 4u
/* The glyph cache's bound, in bytes. */
#define MIN_GLYPH_CACHE (64u << 10)
#define MAX_GLYPH_CACHE (1u << 30)

struct options {
	const char *backend;
	const char *mem_file;
	const char *socket;
	mode_t socket_mode;
	gid_t socket_group;
	uint32_t max_clients;
	uint32_t max_clients_per_uid; /* 0: as max_clients */
	uint32_t hello_timeout_ms;
	uint32_t max_draw_ms;
	uint32_t glyph_cache; /* bytes */
	uint32_t threads;
	struct access_list access; /* --allow-uid, --allow-gid */
	const char *user;	   /* --user: drop to it once the display is open */
	char *backend_spec;	   /* backend with mem_file appended, owned */
	struct panel_config panel; /* --gpio-*, --debounce-ms, --backlight, --idle-timeout */
};

static void usage(FILE *f)
{
	fprintf(f, "Usage: rasterd [OPTION]...\n"
		   "Draw clients' lines and polygons on a display, antialiased and tear-free.\n\n"
		   "  -b, --backend SPEC       output backend (default mem), one of:\n");
	for (size_t i = 0; backend_table[i]; i++)
		fprintf(f, "                             %s\n", backend_table[i]->usage);
	fprintf(f,
		"  -m, --mem-file PATH      the mem backend's file (same as ,file=PATH)\n"
		"  -s, --socket PATH        listening socket (default $RASTERD_SOCKET or\n"
		"                           " DEFAULT_SOCKET "); unused under socket activation\n"
		"      --socket-mode MODE   octal file mode of the socket (default 0660)\n"
		"      --socket-group NAME  group of the socket\n"
		"      --max-clients N      clients at once, 1..%u (default %u)\n"
		"      --max-clients-per-uid N\n"
		"                           clients of one user at once (default: as\n"
		"                           --max-clients, no share)\n"
		"      --hello-timeout MS   close a connection that has not sent HELLO\n"
		"                           within MS ms, %u..%u (default %u)\n"
		"      --max-draw-ms MS     stop a request drawn in bands once they have taken\n"
		"                           MS ms of CPU in all, %u..%u (default %u)\n"
		"      --glyph-cache BYTES  the bound of the glyph cache (text), %u..%u\n"
		"                           (default %u)\n"
		"      --threads N          threads drawing large requests in stripes and\n"
		"                           composing full frames, 1..%u (default: the\n"
		"                           online CPUs, at most %u; 1: no worker thread)\n"
		"      --allow-uid USER     also let USER connect (repeatable; root always may)\n"
		"      --allow-gid GROUP    let members of GROUP connect (repeatable;\n"
		"                           default: the socket's group)\n"
		"      --user USER          run as USER once the display and socket are open\n"
		"      --gpio-backlight CHIP:LINE[:active-low]\n"
		"                           a backlight line: on once the first frame is on\n"
		"                           screen, off when blanked and at exit\n"
		"      --gpio-reset CHIP:LINE[:active-low][:MS]\n"
		"                           a panel reset line, asserted MS ms (default %u,\n"
		"                           1..%u), released, %u ms to settle, then the\n"
		"                           display opens\n"
		"      --gpio-button NAME=CHIP:LINE[:active-low]\n"
		"                           a button, INPUT events to subscribers (at most %u;\n"
		"                           NAME 1..15 of A-Z a-z 0-9 _ -)\n"
		"                           CHIP: gpiochip0, /dev/gpiochip0 or a label;\n"
		"                           LINE: a number or a line name\n"
		"      --debounce-ms MS     a button's state must hold MS ms, 0..%u (default %u)\n"
		"      --backlight NAME|PATH\n"
		"                           a sysfs backlight: /sys/class/backlight/NAME or a\n"
		"                           directory with brightness, max_brightness, bl_power\n"
		"      --idle-timeout S     blank after S s without a frame or a press, 0..%u\n"
		"                           (default 0: never)\n"
		"  -l, --log-level LEVEL    error, warn, info (default) or debug\n"
		"  -h, --help               show this help\n"
		"  -V, --version            show the version\n",
		MAX_MAX_CLIENTS, DEFAULT_MAX_CLIENTS, MIN_HELLO_TIMEOUT_MS, MAX_HELLO_TIMEOUT_MS,
		DEFAULT_HELLO_TIMEOUT_MS, MIN_MAX_DRAW_MS, MAX_MAX_DRAW_MS, DEFAULT_MAX_DRAW_MS,
		MIN_GLYPH_CACHE, MAX_GLYPH_CACHE, TEXT_CACHE_DEFAULT, WORKERS_MAX, DEFAULT_THREADS_CAP,
		GPIO_RESET_DEFAULT_MS, GPIO_RESET_MAX_MS, PANEL_RESET_SETTLE_MS, PANEL_MAX_BUTTONS,
		PANEL_DEBOUNCE_MAX_MS, PANEL_DEBOUNCE_DEFAULT_MS, PANEL_IDLE_MAX_S);
}

static int bad(const char *what, const char *arg)
{
	fprintf(stderr, "rasterd: %s '%s' (try --help)\n", what, arg);
	return -EINVAL;
}

static int parse_mode(const char *arg, mode_t *mode)
{
	char *end;
	unsigned long v = strtoul(arg, &end, 8);

	if (!*arg || *end || v > 0777)
		return bad("--socket-mode wants an octal mode up to 0777, not", arg);
	*mode = (mode_t)v;
	return 0;
}

static int parse_group(const char *arg, gid_t *gid)
{
	struct group *g = getgrnam(arg);

	if (!g)
		return bad("--socket-group: no group named", arg);
	*gid = g->gr_gid;
	return 0;
}

/* A decimal number in lo..hi for option opt. */
static int parse_number(const char *opt, const char *arg, uint32_t lo, uint32_t hi, uint32_t *n)
{
	char *end;
	unsigned long v = strtoul(arg, &end, 10);

	if (!*arg || *end || v < lo || v > hi) {
		fprintf(stderr, "rasterd: %s wants %u..%u, not '%s' (try --help)\n", opt, lo, hi,
			arg);
		return -EINVAL;
	}
	*n = (uint32_t)v;
	return 0;
}

static int parse_level(const char *arg)
{
	int level = log_parse_level(arg);

	if (level < 0)
		return bad("--log-level wants error, warn, info or debug, not", arg);
	log_set_level((enum log_level)level);
	return 0;
}

static int allow(int ret, const char *what, const char *arg)
{
	if (ret == -ENOSPC)
		fprintf(stderr, "rasterd: %s: at most %d\n", what, ACCESS_MAX_IDS);
	else if (ret < 0)
		fprintf(stderr, "rasterd: %s: no user or group '%s'\n", what, arg);
	return ret < 0 ? -EINVAL : 0;
}

/* A GPIO option's words: the library must be there, the words right, a line given once. */
static int gpio_check(const char *opt, const char *arg, int ret, const char *why, bool twice)
{
	if (!gpio_ops) {
		fprintf(stderr,
			"rasterd: %s: this rasterd was built without libgpiod (install "
			"libgpiod-dev and build it again)\n",
			opt);
		return -EINVAL;
	}
	if (ret < 0) {
		fprintf(stderr, "rasterd: %s '%s': %s (try --help)\n", opt, arg, why);
		return -EINVAL;
	}
	if (twice) {
		fprintf(stderr, "rasterd: %s given twice ('%s')\n", opt, arg);
		return -EINVAL;
	}
	return 0;
}

static int parse_gpio_line(const char *opt, const char *arg, struct gpio_spec *s, uint32_t *ms,
			   bool *given)
{
	const char *why = "";
	int ret = gpio_spec_parse(arg, s, ms, &why);

	ret = gpio_check(opt, arg, ret, why, *given);
	*given = true;
	return ret;
}

static int parse_button(struct panel_config *p, const char *arg)
{
	struct gpio_button_spec b;
	const char *why = "";
	int ret = gpio_spec_parse_button(arg, &b, &why);

	ret = gpio_check("--gpio-button", arg, ret, why, false);
	if (ret < 0)
		return ret;
	if (p->nbuttons == PANEL_MAX_BUTTONS) {
		fprintf(stderr, "rasterd: --gpio-button: at most %d buttons\n", PANEL_MAX_BUTTONS);
		return -EINVAL;
	}
	for (unsigned i = 0; i < p->nbuttons; i++) {
		if (strcmp(p->buttons[i].name, b.name) == 0) {
			fprintf(stderr, "rasterd: --gpio-button: two buttons named '%s'\n", b.name);
			return -EINVAL;
		}
	}
	p->buttons[p->nbuttons++] = b;
	return 0;
}

enum {
	OPT_SOCKET_MODE = 256,
	OPT_SOCKET_GROUP,
	OPT_MAX_CLIENTS,
	OPT_MAX_CLIENTS_PER_UID,
	OPT_HELLO_TIMEOUT,
	OPT_MAX_DRAW,
	OPT_ALLOW_UID,
	OPT_ALLOW_GID,
	OPT_USER,
	OPT_GPIO_BACKLIGHT,
	OPT_GPIO_RESET,
	OPT_GPIO_BUTTON,
	OPT_DEBOUNCE,
	OPT_BACKLIGHT,
	OPT_IDLE_TIMEOUT,
	OPT_GLYPH_CACHE,
	OPT_THREADS,
};

static const struct option long_options[] = {
	{"backend", required_argument, NULL, 'b'},
	{"mem-file", required_argument, NULL, 'm'},
	{"socket", required_argument, NULL, 's'},
	{"socket-mode", required_argument, NULL, OPT_SOCKET_MODE},
	{"socket-group", required_argument, NULL, OPT_SOCKET_GROUP},
	{"max-clients", required_argument, NULL, OPT_MAX_CLIENTS},
	{"max-clients-per-uid", required_argument, NULL, OPT_MAX_CLIENTS_PER_UID},
	{"hello-timeout", required_argument, NULL, OPT_HELLO_TIMEOUT},
	{"max-draw-ms", required_argument, NULL, OPT_MAX_DRAW},
	{"glyph-cache", required_argument, NULL, OPT_GLYPH_CACHE},
	{"threads", required_argument, NULL, OPT_THREADS},
	{"allow-uid", required_argument, NULL, OPT_ALLOW_UID},
	{"allow-gid", required_argument, NULL, OPT_ALLOW_GID},
	{"user", required_argument, NULL, OPT_USER},
	{"gpio-backlight", required_argument, NULL, OPT_GPIO_BACKLIGHT},
	{"gpio-reset", required_argument, NULL, OPT_GPIO_RESET},
	{"gpio-button", required_argument, NULL, OPT_GPIO_BUTTON},
	{"debounce-ms", required_argument, NULL, OPT_DEBOUNCE},
	{"backlight", required_argument, NULL, OPT_BACKLIGHT},
	{"idle-timeout", required_argument, NULL, OPT_IDLE_TIMEOUT},
	{"log-level", required_argument, NULL, 'l'},
	{"help", no_argument, NULL, 'h'},
	{"version", no_argument, NULL, 'V'},
	{NULL, 0, NULL, 0},
};

/* The panel's options: 0 or -EINVAL. */
static int parse_panel_option(struct panel_config *p, int opt, const char *arg)
{
	switch (opt) {
	case OPT_GPIO_BACKLIGHT:
		return parse_gpio_line("--gpio-backlight", arg, &p->backlight, NULL,
				       &p->has_backlight);
	case OPT_GPIO_RESET:
		return parse_gpio_line("--gpio-reset", arg, &p->reset, &p->reset_ms, &p->has_reset);
	case OPT_GPIO_BUTTON:
		return parse_button(p, arg);
	case OPT_DEBOUNCE:
		return parse_number("--debounce-ms", arg, 0, PANEL_DEBOUNCE_MAX_MS,
				    &p->debounce_ms);
	case OPT_BACKLIGHT:
		if (!*arg)
			return bad("--backlight wants a name or a directory, not", arg);
		p->sysfs = arg;
		return 0;
	case OPT_IDLE_TIMEOUT:
		return parse_number("--idle-timeout", arg, 0, PANEL_IDLE_MAX_S, &p->idle_timeout_s);
	default:
		fprintf(stderr, "rasterd: try --help\n");
		return -EINVAL;
	}
}

/* One option: 0, 1 to exit successfully (help, version), or -EINVAL. */
static int parse_option(struct options *o, int opt, const char *arg)
{
	switch (opt) {
	case 'b':
		o->backend = arg;
		return 0;
	case 'm':
		o->mem_file = arg;
		return 0;
	case 's':
		o->socket = arg;
		return 0;
	case OPT_SOCKET_MODE:
		return parse_mode(arg, &o->socket_mode);
	case OPT_SOCKET_GROUP:
		return parse_group(arg, &o->socket_group);
	case OPT_MAX_CLIENTS:
		return parse_number("--max-clients", arg, 1, MAX_MAX_CLIENTS, &o->max_clients);
	case OPT_MAX_CLIENTS_PER_UID:
		return parse_number("--max-clients-per-uid", arg, 1, MAX_MAX_CLIENTS,
				    &o->max_clients_per_uid);
	case OPT_HELLO_TIMEOUT:
		return parse_number("--hello-timeout", arg, MIN_HELLO_TIMEOUT_MS,
				    MAX_HELLO_TIMEOUT_MS, &o->hello_timeout_ms);
	case OPT_MAX_DRAW:
		return parse_number("--max-draw-ms", arg, MIN_MAX_DRAW_MS, MAX_MAX_DRAW_MS,
				    &o->max_draw_ms);
	case OPT_GLYPH_CACHE:
		return parse_number("--glyph-cache", arg, MIN_GLYPH_CACHE, MAX_GLYPH_CACHE,
				    &o->glyph_cache);
	case OPT_THREADS:
		return parse_number("--threads", arg, 1, WORKERS_MAX, &o->threads);
	case OPT_ALLOW_UID:
		return allow(access_allow_uid(&o->access, arg), "--allow-uid", arg);
	case OPT_ALLOW_GID:
		return allow(access_allow_gid(&o->access, arg), "--allow-gid", arg);
	case OPT_USER:
		o->user = arg;
		return 0;
	case 'l':
		return parse_level(arg);
	case 'h':
		usage(stdout);
		return 1;
	case 'V':
		printf("rasterd %s (protocol %d)\n", RASTERD_VERSION, PROTO_VERSION);
		return 1;
	default:
		return parse_panel_option(&o->panel, opt, arg);
	}
}

/* The backend spec with --mem-file folded in. */
static int finish_options(struct options *o)
{
	size_t len;

	if (!backend_find(o->backend))
		return bad("unknown or not built backend", o->backend);
	if (!o->mem_file)
		return (o->backend_spec = strdup(o->backend)) ? 0 : -ENOMEM;
	if (strncmp(o->backend, "mem", 3) != 0 || (o->backend[3] && o->backend[3] != ':' && o->backend[3] != ','))
		return bad("--mem-file needs the mem backend, not", o->backend);
	len = strlen(o->backend) + strlen(o->mem_file) + 8;
	o->backend_spec = malloc(len);
	if (!o->backend_spec)
		return -ENOMEM;
	snprintf(o->backend_spec, len, "%s%s,file=%s", o->backend, o->backend[3] ? "" : ":",
		 o->mem_file);
	return 0;
}

static int parse_options(struct options *o, int argc, char **argv)
{
	const char *env = getenv("RASTERD_SOCKET");
	int opt, ret;

	*o = (struct options){
		.backend = "mem",
		.socket = env && *env ? env : DEFAULT_SOCKET,
		.socket_mode = DEFAULT_SOCKET_MODE,
		.socket_group = (gid_t)-1,
		.max_clients = DEFAULT_MAX_CLIENTS,
		.hello_timeout_ms = DEFAULT_HELLO_TIMEOUT_MS,
		.max_draw_ms = DEFAULT_MAX_DRAW_MS,
		.glyph_cache = TEXT_CACHE_DEFAULT,
		.threads = workers_default(DEFAULT_THREADS_CAP),
		.panel.debounce_ms = PANEL_DEBOUNCE_DEFAULT_MS,
	};
	while ((opt = getopt_long(argc, argv, "b:m:s:l:hV", long_options, NULL)) != -1) {
		ret = parse_option(o, opt, optarg);
		if (ret != 0)
			return ret;
	}
	if (optind < argc)
		return bad("unexpected argument", argv[optind]);
	if (!o->max_clients_per_uid || o->max_clients_per_uid > o->max_clients)
		o->max_clients_per_uid = o->max_clients;
	return finish_options(o);
}

/* The listening socket: systemd's, or our own at o->socket (*created set). */
static int open_listener(const struct options *o, bool *created)
{
	int fd = systemd_listen_fd();

	*created = false;
	if (fd >= 0) {
		log_info("listening on the socket passed by systemd");
		return fd;
	}
	fd = listener_open(o->socket, o->socket_mode, o->socket_group);
	if (fd >= 0) {
		*created = true;
		log_info("listening on %s", o->socket);
	}
	return fd;
}

static int run(struct options *o)
{
	struct server srv;
	struct server_config cfg = {
		.backend = o->backend_spec,
		.version = RASTERD_VERSION,
		.listen_fd = -1,
		.max_clients = o->max_clients,
		.max_clients_per_uid = o->max_clients_per_uid,
		.hello_timeout_ms = o->hello_timeout_ms,
		.max_draw_ms = o->max_draw_ms,
		.glyph_cache = o->glyph_cache,
		.threads = o->threads,
		.access = &o->access,
		.panel = &o->panel,
		.gpio = gpio_ops,
	};
	bool created;
	sigset_t stop;
	int ret;

	server_signal_mask(&stop);
	sigprocmask(SIG_BLOCK, &stop, NULL);
	cfg.listen_fd = open_listener(o, &created);
	if (cfg.listen_fd < 0)
		return cfg.listen_fd;
	access_default(&o->access, cfg.listen_fd, created ? o->socket : NULL);
	ret = server_init(&srv, &cfg);
	if (ret == 0 && o->user)
		ret = access_drop(o->user);
	if (ret == 0) {
		systemd_notify("READY=1");
		ret = server_run(&srv);
		systemd_notify("STOPPING=1");
	}
	server_finish(&srv);
	if (created)
		unlink(o->socket);
	return ret;
}

int main(int argc, char **argv)
{
	struct options o;
	int ret = parse_options(&o, argc, argv);

	if (ret == 0)
		ret = run(&o);
	free(o.backend_spec);
	if (ret == 1)
		return 0;
	return ret < 0 ? (ret == -EINVAL ? 2 : 1) : 0;
}
