// SPDX-License-Identifier: MIT
/*
 * librasterd.so and librasterd.a export exactly the calls rasterd.h
 * declares with RD_EXPORT: compared through nm on the built libraries
 * (found beside this program's directory) and a scan of the header (run
 * from the source tree, as `make check` does).
 */
#include <libgen.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../check.h"

#define MAX_NAMES 128

struct names {
	char v[MAX_NAMES][256];
	size_t n;
};

static bool has(const struct names *s, const char *name)
{
	for (size_t i = 0; i < s->n; i++)
		if (!strcmp(s->v[i], name))
			return true;
	return false;
}

static void add(struct names *s, const char *name)
{
	if (s->n < MAX_NAMES && !has(s, name))
		snprintf(s->v[s->n++], sizeof(s->v[0]), "%s", name);
}

/* Global defined symbols of the library, by nm: dynamic ones of a shared one. */
static bool exported(const char *lib, bool shared, struct names *out)
{
	char cmd[600], line[256], type, name[200];
	FILE *p;

	snprintf(cmd, sizeof(cmd), "nm %s --defined-only '%s'", shared ? "-D" : "-g", lib);
	p = popen(cmd, "r");
	if (!p)
		return false;
	while (fgets(line, sizeof(line), p))
		if (sscanf(line, "%*s %c %199s", &type, name) == 2 && type >= 'A' && type <= 'Z')
			add(out, name);
	return pclose(p) == 0;
}

/* Names declared as "RD_EXPORT <type> [*]name(" in the header. */
static bool declared(const char *header, struct names *out)
{
	char line[256], *s, *paren;
	FILE *f = fopen(header, "r");

	if (!f)
		return false;
	while (fgets(line, sizeof(line), f)) {
		if (strncmp(line, "RD_EXPORT ", 10) || !(paren = strchr(line, '(')))
			continue;
		*paren = '\0';
		s = strrchr(line, ' ');
		s = s ? s + 1 : line;
		while (*s == '*')
			s++;
		add(out, s);
	}
	fclose(f);
	return true;
}

/* The library beside this program's directory: $(B)/tests/../NAME */
static void library_path(char *buf, size_t cap, const char *name)
{
	char self[400];
	ssize_t n = readlink("/proc/self/exe", self, sizeof(self) - 1);

	self[n > 0 ? n : 0] = '\0';
	snprintf(buf, cap, "%s/../%s", dirname(self), name);
}

static void only_declared_calls_are_exported(const char *name, bool shared)
{
	struct names exp = { 0 }, decl = { 0 };
	char lib[512];

	library_path(lib, sizeof(lib), name);
	CHECK(exported(lib, shared, &exp), "nm %s", lib);
	CHECK(declared("client/rasterd.h", &decl), "read client/rasterd.h");
	CHECK(decl.n >= 25, "only %zu declarations found", decl.n);
	for (size_t i = 0; i < exp.n; i++)
		CHECK(has(&decl, exp.v[i]), "%s is exported but not declared", exp.v[i]);
	for (size_t i = 0; i < decl.n; i++)
		CHECK(has(&exp, decl.v[i]), "%s is declared but not exported", decl.v[i]);
	CHECK(!has(&exp, "proto_encode") && !has(&exp, "conn_queue"), "internals hidden");
}

static void shared_library_exports_only_declared_calls(void)
{
	only_declared_calls_are_exported("librasterd.so", true);
}

static void static_library_exports_only_declared_calls(void)
{
	only_declared_calls_are_exported("librasterd.a", false);
}

int main(void)
{
	RUN(shared_library_exports_only_declared_calls);
	RUN(static_library_exports_only_declared_calls);
	return check_done();
}
