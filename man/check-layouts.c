/* SPDX-License-Identifier: MIT */
/*
 * check-layouts PAGE: rasterd-protocol(7)'s layouts against proto.h as
 * the compiler lays it out. Every subsection "NAME (N)" must carry the
 * opcode proto.h gives NAME, its "Payload S bytes" the size of the
 * message's struct, and every row "OFFSET Ta TYPE Ta Va FIELD" of its
 * table the offset and the size of that field of that struct. A table
 * under no known layout, a field or a type unknown here, and a page with
 * no table at all fail too. Prints one "ok - " / "not ok - " line each.
 */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "proto.h"

/* A documented message: its opcode and the struct of its fixed payload (NULL: prose only). */
struct message {
	const char *name;
	unsigned opcode;
	const char *layout;
	size_t size;
};

#define MSG(n, st) {#n, PROTO_##n, #st, sizeof(struct st)}
#define PROSE(n) {#n, PROTO_##n, NULL, 0}

static const struct message messages[] = {
	MSG(HELLO, proto_hello), MSG(SET_COLOR, proto_set_color), MSG(SET_AA, proto_set_aa),
	MSG(SET_STROKE, proto_set_stroke), MSG(SET_FILL_RULE, proto_set_fill_rule),
	MSG(SET_CLIP, proto_set_clip), MSG(CLEAR, proto_clear), PROSE(LINE), PROSE(POLYLINE),
	PROSE(POLYGON), PROSE(RECT), MSG(SET_LAYER, proto_set_layer), PROSE(PRESENT),
	MSG(SYNC, proto_sync), MSG(SNAPSHOT, proto_snapshot), PROSE(SEGMENTS), PROSE(POLYGONS),
	MSG(MESH, proto_mesh), MSG(SET_DEPTH, proto_set_depth),
	MSG(CLEAR_DEPTH, proto_clear_depth), MSG(FREE_BUFFERS, proto_free_buffers),
	MSG(SET_FILL_METHOD, proto_set_fill_method), PROSE(TESSELLATE),
	MSG(TEXTURE, proto_texture), MSG(TEXTURE_DATA, proto_texture_rect),
	MSG(TEXTURE_MEMFD, proto_texture_memfd), MSG(TEXTURE_DAMAGE, proto_texture_rect),
	MSG(FREE_TEXTURE, proto_free_texture), MSG(SET_TEXTURE, proto_set_texture),
	{"IMAGE", PROTO_IMAGE, "proto_image", sizeof(struct proto_image) + 4 * sizeof(struct proto_point)},
	MSG(SET_BLEND, proto_set_blend), MSG(SET_STENCIL, proto_set_stencil),
	MSG(CLEAR_STENCIL, proto_clear_stencil), MSG(SET_MASK, proto_set_mask),
	MSG(CLEAR_MASK, proto_clear_mask), MSG(SET_COLOR_WRITE, proto_set_color_write),
	MSG(ACCUM, proto_accum), MSG(MOTION, proto_motion), MSG(FLOOD, proto_flood),
	MSG(STATS, proto_stats), MSG(SUBSCRIBE, proto_subscribe), MSG(BLANK, proto_blank),
	MSG(SET_BRIGHTNESS, proto_set_brightness), MSG(FONT_OPEN, proto_font_open),
	MSG(FONT_MEMFD, proto_font_memfd), MSG(FONT_CLOSE, proto_font_close),
	MSG(TEXT, proto_text), MSG(TEXT_MEASURE, proto_text),
	MSG(SERVER_INFO, proto_server_info),
	MSG(WELCOME, proto_welcome), MSG(ERROR, proto_error_event),
	MSG(PRESENTED, proto_presented), MSG(SYNC_DONE, proto_sync_done),
	MSG(SNAPSHOT_DATA, proto_snapshot_data), MSG(TRIANGLES, proto_triangles),
	MSG(STATS_DATA, proto_stats_data), MSG(INPUT, proto_input), MSG(POWER, proto_power),
	MSG(TEXT_EXTENTS, proto_text_extents), MSG(SERVER_INFO_DATA, proto_server_info_data),
};

struct field {
	const char *layout, *name;
	size_t offset, size;
};

#define F(st, f) {#st, #f, offsetof(struct st, f), sizeof(((struct st *)0)->f)}

static const struct field fields[] = {
	F(proto_header, opcode), F(proto_header, flags), F(proto_header, size),
	F(proto_hello, version), F(proto_set_color, argb), F(proto_set_aa, mode),
	F(proto_set_aa, seed), F(proto_set_stroke, width), F(proto_set_stroke, cap),
	F(proto_set_stroke, join), F(proto_set_stroke, miter_limit),
	F(proto_set_fill_rule, rule), F(proto_set_clip, x), F(proto_set_clip, y),
	F(proto_set_clip, w), F(proto_set_clip, h), F(proto_clear, argb),
	F(proto_set_layer, x), F(proto_set_layer, y), F(proto_set_layer, w),
	F(proto_set_layer, h), F(proto_set_layer, z), F(proto_set_layer, visible),
	F(proto_sync, token), F(proto_snapshot, x), F(proto_snapshot, y), F(proto_snapshot, w),
	F(proto_snapshot, h), F(proto_mesh, nvertices), F(proto_mesh, nindices),
	F(proto_mesh, attrs), F(proto_mesh, topology), F(proto_mesh, index_size),
	F(proto_set_depth, enable), F(proto_set_depth, func), F(proto_set_depth, write),
	F(proto_clear_depth, z), F(proto_free_buffers, buffers),
	F(proto_set_fill_method, method), F(proto_texture, id), F(proto_texture, width),
	F(proto_texture, height), F(proto_texture, format), F(proto_texture_rect, id),
	F(proto_texture_rect, format), F(proto_texture_rect, x), F(proto_texture_rect, y),
	F(proto_texture_rect, w), F(proto_texture_rect, h), F(proto_texture_memfd, id),
	F(proto_texture_memfd, width), F(proto_texture_memfd, height),
	F(proto_texture_memfd, format), F(proto_texture_memfd, stride),
	F(proto_texture_memfd, reserved), F(proto_texture_memfd, offset),
	F(proto_free_texture, id), F(proto_set_texture, id), F(proto_set_texture, filter),
	F(proto_set_texture, wrap_u), F(proto_set_texture, wrap_v), F(proto_image, id),
	F(proto_image, filter),
	/* IMAGE's four corners follow its struct */
	{"proto_image", "q", sizeof(struct proto_image), 4 * sizeof(struct proto_point)},
	F(proto_set_blend, op), F(proto_set_stencil, enable), F(proto_set_stencil, func),
	F(proto_set_stencil, ref), F(proto_set_stencil, mask), F(proto_set_stencil, write_mask),
	F(proto_set_stencil, reserved), F(proto_set_stencil, op_fail),
	F(proto_set_stencil, op_pass), F(proto_set_stencil, reserved2),
	F(proto_clear_stencil, value), F(proto_set_mask, use), F(proto_set_mask, write),
	F(proto_set_mask, op), F(proto_clear_mask, value), F(proto_set_color_write, enable),
	F(proto_accum, op), F(proto_accum, value), F(proto_motion, samples),
	F(proto_motion, time), F(proto_motion, seed), F(proto_motion, ncontours),
	F(proto_motion, pivot_x), F(proto_motion, pivot_y), F(proto_motion, from),
	F(proto_motion, to), F(proto_flood, x), F(proto_flood, y), F(proto_flood, mode),
	F(proto_flood, connectivity), F(proto_flood, boundary), F(proto_flood, tolerance),
	F(proto_stats, token), F(proto_subscribe, events), F(proto_blank, blank),
	F(proto_set_brightness, percent), F(proto_font_open, id), F(proto_font_open, kind),
	F(proto_font_open, index), F(proto_font_open, len), F(proto_font_memfd, id),
	F(proto_font_memfd, index), F(proto_font_memfd, offset), F(proto_font_memfd, length),
	F(proto_font_close, id), F(proto_text, font), F(proto_text, fallback),
	F(proto_text, size), F(proto_text, x), F(proto_text, y), F(proto_text, m),
	F(proto_text, align), F(proto_text, baseline), F(proto_text, direction),
	F(proto_text, hinting), F(proto_text, language), F(proto_text, token),
	F(proto_text, len), F(proto_welcome, version), F(proto_welcome, width),
	F(proto_welcome, height), F(proto_welcome, format), F(proto_welcome, caps),
	F(proto_welcome, max_message), F(proto_welcome, max_points),
	F(proto_welcome, max_contours), F(proto_welcome, max_clients),
	F(proto_welcome, max_client_memory), F(proto_error_event, request),
	F(proto_error_event, code), F(proto_error_event, len), F(proto_presented, frame),
	F(proto_presented, reserved), F(proto_presented, output_frame),
	F(proto_presented, time_ns), F(proto_sync_done, token), F(proto_snapshot_data, x),
	F(proto_snapshot_data, y), F(proto_snapshot_data, w), F(proto_snapshot_data, h),
	F(proto_snapshot_data, total_w), F(proto_snapshot_data, total_h),
	F(proto_triangles, request), F(proto_triangles, count), F(proto_triangles, total),
	F(proto_triangles, reserved), F(proto_stats_data, token), F(proto_stats_data, width),
	F(proto_stats_data, height), F(proto_stats_data, textures), F(proto_stats_data, pixels),
	F(proto_stats_data, depth), F(proto_stats_data, stencil), F(proto_stats_data, mask),
	F(proto_stats_data, accum), F(proto_stats_data, texture_bytes),
	F(proto_stats_data, total), F(proto_stats_data, limit), F(proto_input, button),
	F(proto_input, pressed), F(proto_input, time_ns), F(proto_input, name),
	F(proto_power, blanked), F(proto_power, brightness), F(proto_power, reason),
	F(proto_power, reserved), F(proto_text_extents, token), F(proto_text_extents, glyphs),
	F(proto_text_extents, advance_x), F(proto_text_extents, advance_y),
	F(proto_text_extents, ink_x0), F(proto_text_extents, ink_y0),
	F(proto_text_extents, ink_x1), F(proto_text_extents, ink_y1),
	F(proto_text_extents, ascent), F(proto_text_extents, descent),
	F(proto_text_extents, line_gap), F(proto_server_info, token),
	F(proto_server_info_data, token), F(proto_server_info_data, version_len),
	F(proto_server_info_data, backend_len), F(proto_server_info_data, backends_len),
};

#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

/* Bytes of a type as the tables spell it, 0 for one unknown. */
static size_t type_size(const char *t)
{
	static const struct {
		const char *name;
		size_t size;
	} types[] = {
		{"u8", 1},    {"u16", 2},  {"u32", 4},	  {"i32", 4},	   {"f32", 4},
		{"u64", 8},   {"f64", 8},  {"f64[4]", 32}, {"char[8]", 8}, {"char[16]", 16},
		{"pose", sizeof(struct proto_pose)},	  {"point[4]", 4 * sizeof(struct proto_point)},
	};

	for (size_t i = 0; i < COUNT(types); i++)
		if (!strcmp(types[i].name, t))
			return types[i].size;
	return 0;
}

static const struct message *message_named(const char *name)
{
	for (size_t i = 0; i < COUNT(messages); i++)
		if (!strcmp(messages[i].name, name))
			return &messages[i];
	return NULL;
}

static const struct field *field_of(const char *layout, const char *name)
{
	for (size_t i = 0; i < COUNT(fields); i++)
		if (!strcmp(fields[i].layout, layout) && !strcmp(fields[i].name, name))
			return &fields[i];
	return NULL;
}

static int failures;

static void report(bool ok, const char *what, const char *line)
{
	if (ok)
		return;
	printf("not ok - %s: %s", what, line);
	failures++;
}

/* ".Ss NAME (N)": name set, the message's layout returned (NULL: none or prose). */
static const char *subsection(const char *line, char name[64])
{
	const struct message *m;
	int n;

	name[0] = '\0';
	if (sscanf(line, ".Ss %63s (%i)", name, &n) != 2) {
		name[0] = '\0';
		return NULL;
	}
	m = message_named(name);
	report(m != NULL, "a subsection of no message known here", line);
	if (!m)
		return NULL;
	report(m->opcode == (unsigned)n, "opcode differs from proto.h's", line);
	return m->layout;
}

/* "Payload S bytes" of the current message. */
static void payload(const char *line, const char *name)
{
	const struct message *m = name ? message_named(name) : NULL;
	unsigned s;

	if (!m || !m->layout || sscanf(line, "Payload %u bytes", &s) != 1)
		return;
	report(s == m->size, "payload size differs from proto.h's", line);
}

/* ".It OFFSET Ta TYPE Ta Va FIELD" under layout. */
static void row(const char *line, const char *layout)
{
	char type[32], name[64];
	unsigned off;
	const struct field *f;

	if (sscanf(line, ".It %u Ta %31s Ta Va %63s", &off, type, name) != 3)
		return;
	report(layout != NULL, "a layout row under no known layout", line);
	if (!layout)
		return;
	f = field_of(layout, name);
	report(f != NULL, "a field proto.h's struct lacks", line);
	report(type_size(type) != 0, "a type unknown here", line);
	if (f) {
		report(f->offset == off, "offset differs from proto.h's", line);
		report(f->size == type_size(type), "type's size differs from proto.h's", line);
	}
}

int main(int argc, char **argv)
{
	FILE *page = argc == 2 ? fopen(argv[1], "r") : NULL;
	char line[512], name[64] = "";
	const char *layout = NULL;
	unsigned rows = 0;

	if (!page) {
		fprintf(stderr, "usage: check-layouts rasterd-protocol.7\n");
		return 2;
	}
	while (fgets(line, sizeof(line), page)) {
		if (!strncmp(line, ".Sh ", 4)) {
			/* the header's table is MESSAGES' */
			layout = strcmp(line, ".Sh MESSAGES\n") ? NULL : "proto_header";
			name[0] = '\0';
		} else if (!strncmp(line, ".Ss ", 4)) {
			layout = subsection(line, name);
		} else if (!strncmp(line, "Payload ", 8)) {
			payload(line, name[0] ? name : NULL);
		} else if (!strncmp(line, ".It ", 4) && strstr(line, " Ta Va ")) {
			row(line, layout);
			rows++;
		}
	}
	fclose(page);
	report(rows > 0, "no layout rows found", "(the table form changed?)\n");
	if (!failures)
		printf("ok - rasterd-protocol.7's %u layout rows equal proto.h's offsets and sizes\n",
		       rows);
	return failures ? 1 : 0;
}
