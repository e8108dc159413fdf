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
#include "listener.h"
#include "log.h"
#include "proto.h"
#include "server.h"
#include "systemd.h"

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
	struct access_list access; /* --allow-uid, --allow-gid */
	const char *user;	   /* --user: drop to it once the display is open */
	char *backend_spec;	   /* backend with mem_file appended, owned */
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
		"      --allow-uid USER     also let USER connect (repeatable; root always may)\n"
		"      --allow-gid GROUP    let members of GROUP connect (repeatable;\n"
		"                           default: the socket's group)\n"
		"      --user USER          run as USER once the display and socket are open\n"
		"  -l, --log-level LEVEL    error, warn, info (default) or debug\n"
		"  -h, --help               show this help\n"
		"  -V, --version            show the version\n",
		MAX_MAX_CLIENTS, DEFAULT_MAX_CLIENTS, MIN_HELLO_TIMEOUT_MS, MAX_HELLO_TIMEOUT_MS,
		DEFAULT_HELLO_TIMEOUT_MS, MIN_MAX_DRAW_MS, MAX_MAX_DRAW_MS, DEFAULT_MAX_DRAW_MS);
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
	{"allow-uid", required_argument, NULL, OPT_ALLOW_UID},
	{"allow-gid", required_argument, NULL, OPT_ALLOW_GID},
	{"user", required_argument, NULL, OPT_USER},
	{"log-level", required_argument, NULL, 'l'},
	{"help", no_argument, NULL, 'h'},
	{"version", no_argument, NULL, 'V'},
	{NULL, 0, NULL, 0},
};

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
		fprintf(stderr, "rasterd: try --help\n");
		return -EINVAL;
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
	if (strncmp(o->backend, "mem", 3) != 0 || (o->backend[3] && o->backend[3] != ':'))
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
		.listen_fd = -1,
		.max_clients = o->max_clients,
		.max_clients_per_uid = o->max_clients_per_uid,
		.hello_timeout_ms = o->hello_timeout_ms,
		.max_draw_ms = o->max_draw_ms,
		.access = &o->access,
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
