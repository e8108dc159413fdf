// SPDX-License-Identifier: MIT
/*
 * SERVER_INFO through the real daemon on the mem backend. Its answer
 * names the daemon's version as `rasterd --version` prints it and as the
 * build's VERSION says, the backend spec the daemon was started with, and
 * the backends built in as `rasterd --help` lists them. Bad requests (a
 * word short, a word long, a flag, before HELLO) are refused by number
 * with the right code and leave the connection usable. librasterd's
 * rd_server_info() says the same, and `rasterctl info` prints it with the
 * layer's memory.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "harness.h"
#include "rasterd.h"

static struct daemon d;
static char out[16384];

/* The version `rasterd --version` prints ("rasterd V (protocol N)"), into v. */
static bool cli_version(char *v, size_t cap)
{
	char fmt[32];

	if (rasterd_run((const char *[]){"--version", NULL}, NULL, out, sizeof(out)) != 0)
		return false;
	snprintf(fmt, sizeof(fmt), "rasterd %%%zus (protocol", cap - 1);
	return sscanf(out, fmt, v) == 1;
}

/*
 * The backends `rasterd --help` lists under --backend, their names one
 * blank apart, into names: the first word of each usage line, up to ':',
 * ',' or '['.
 */
static bool cli_backends(char *names, size_t cap)
{
	const char *p;
	size_t len = 0;

	names[0] = '\0';
	if (rasterd_run((const char *[]){"--help", NULL}, NULL, out, sizeof(out)) != 0 ||
	    !(p = strstr(out, "one of:\n")))
		return false;
	for (p = strchr(p, '\n') + 1; !strncmp(p, "                             ", 29);
	     p = strchr(p, '\n') + 1) {
		p += 29;
		len += (size_t)snprintf(names + len, cap - len, "%s%.*s", len ? " " : "",
					(int)strcspn(p, ":,[ \n"), p);
		if (len >= cap)
			return false;
	}
	return len > 0;
}

/* The SERVER_INFO_DATA answering token; false when none came. */
static bool ask(struct client *c, uint32_t token, struct proto_event *ev)
{
	client_send(c, PROTO_SERVER_INFO, 0, &(struct proto_server_info){token}, 4, NULL, 0);
	return client_wait(c, PROTO_SERVER_INFO_DATA, ev, HARNESS_TIMEOUT_MS) == 1 &&
	       ev->u.server_info.d.token == token;
}

static bool text_is(const char *text, uint32_t len, const char *s)
{
	return len == strlen(s) && !memcmp(text, s, len);
}

static void the_answer_names_the_real_daemon(void)
{
	char version[64], backends[256], spec[256];
	struct client *c = client_open(&d);
	struct proto_event ev;

	CHECK(cli_version(version, sizeof(version)) && !strcmp(version, MAKE_VERSION),
	      "rasterd --version says '%s', the build %s", version, MAKE_VERSION);
	CHECK(cli_backends(backends, sizeof(backends)) && !strncmp(backends, "mem", 3),
	      "rasterd --help lists backends '%s'", backends);
	snprintf(spec, sizeof(spec), "mem:48x32:rgb565,file=%s", d.mem);
	if (!c) {
		CHECK(0, "connect");
		return;
	}
	CHECK(c->welcome.caps & PROTO_CAPS_SERVER_INFO, "WELCOME caps %#x", c->welcome.caps);
	if (!ask(c, 0xc0ffee, &ev)) {
		CHECK(0, "no SERVER_INFO_DATA 0xc0ffee");
		client_close(c);
		return;
	}
	CHECK(text_is(ev.u.server_info.version, ev.u.server_info.d.version_len, version),
	      "version '%.*s', rasterd --version '%s'", (int)ev.u.server_info.d.version_len,
	      ev.u.server_info.version, version);
	CHECK(text_is(ev.u.server_info.backend, ev.u.server_info.d.backend_len, spec),
	      "backend '%.*s', started as '%s'", (int)ev.u.server_info.d.backend_len,
	      ev.u.server_info.backend, spec);
	CHECK(text_is(ev.u.server_info.backends, ev.u.server_info.d.backends_len, backends),
	      "backends '%.*s', --help lists '%s'", (int)ev.u.server_info.d.backends_len,
	      ev.u.server_info.backends, backends);
	client_close(c);
}

/* The next ERROR names request and code. */
static bool refused(struct client *c, uint32_t request, uint32_t code)
{
	struct proto_event ev;

	return client_wait(c, PROTO_ERROR, &ev, HARNESS_TIMEOUT_MS) == 1 &&
	       ev.u.error.e.request == request && ev.u.error.e.code == code;
}

static void bad_requests_are_refused_cleanly(void)
{
	uint32_t words[2] = {1, 2}, n;
	struct client *c = client_connect(&d);
	struct proto_event ev;

	if (!c) {
		CHECK(0, "connect");
		return;
	}
	n = client_send(c, PROTO_SERVER_INFO, 0, words, 4, NULL, 0);
	CHECK(refused(c, n, PROTO_ERR_STATE), "SERVER_INFO before HELLO not refused as STATE");
	client_close(c);

	c = client_open(&d);
	if (!c) {
		CHECK(0, "connect");
		return;
	}
	n = client_send(c, PROTO_SERVER_INFO, 0, NULL, 0, NULL, 0);
	CHECK(refused(c, n, PROTO_ERR_BAD_SIZE), "SERVER_INFO a word short");
	n = client_send(c, PROTO_SERVER_INFO, 0, words, 8, NULL, 0);
	CHECK(refused(c, n, PROTO_ERR_BAD_SIZE), "SERVER_INFO a word long");
	n = client_send(c, PROTO_SERVER_INFO, 1, words, 4, NULL, 0);
	CHECK(refused(c, n, PROTO_ERR_BAD_VALUE), "SERVER_INFO with a flag");
	CHECK(ask(c, 9, &ev) && client_sync(c) == 0, "the connection is not usable after them");
	client_close(c);
}

static void the_library_and_rasterctl_say_it(void)
{
	struct rd_server_info s;
	struct rd_conn *conn;
	char version[64], cmd[512], line[512];
	size_t len = 0;
	FILE *p;

	CHECK(cli_version(version, sizeof(version)), "rasterd --version");
	if (rd_connect(d.socket, &conn) < 0) {
		CHECK(0, "rd_connect");
		return;
	}
	CHECK(rd_server_info(conn, NULL) == -EINVAL, "a NULL out accepted");
	CHECK(rd_server_info(conn, &s) == 0 && !strcmp(s.version, version) &&
		      !strncmp(s.backend, "mem:48x32:rgb565,file=", 22) &&
		      !strncmp(s.backends, "mem", 3),
	      "rd_server_info: '%s' '%s' '%s'", s.version, s.backend, s.backends);
	rd_disconnect(conn);

	snprintf(cmd, sizeof(cmd), "%s --socket '%s' color rebeccapurple clearstencil 1 info",
		 RASTERCTL_BIN, d.socket);
	p = popen(cmd, "r");
	out[0] = '\0';
	while (p && fgets(line, sizeof(line), p))
		len += (size_t)snprintf(out + len, sizeof(out) - len, "%s", line);
	CHECK(p && pclose(p) == 0, "rasterctl info failed: %s", out);
	snprintf(line, sizeof(line), "daemon    rasterd %s\n", version);
	CHECK(strstr(out, line) && strstr(out, "backend   mem:48x32:rgb565,file=") &&
		      strstr(out, "backends  mem") && strstr(out, "layer     48x32, 0 textures\n") &&
		      strstr(out, "memory    stencil 1536 bytes\n"),
	      "rasterctl info printed: %s", out);
}

int main(void)
{
	if (daemon_start(&d, "48x32:rgb565", NULL) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(the_answer_names_the_real_daemon);
	RUN(bad_requests_are_refused_cleanly);
	RUN(the_library_and_rasterctl_say_it);
	CHECK(daemon_stop(&d) == 0, "daemon exit status");
	return check_done();
}
