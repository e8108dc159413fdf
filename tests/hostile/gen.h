/* SPDX-License-Identifier: MIT */
/*
 * Adversarial legal requests: drawing requests made at random within
 * every limit of proto/proto.h, from families chosen to cost the daemon
 * what its cost model (daemon/band.h) may not foresee: wide strokes with
 * every cap and join, flat, tall, huge and tiny polygons, many contours
 * and batches, segments spanning +-1e7, zigzags of repeated points,
 * triangle meshes (full-surface, slivers, huge, depth tested),
 * tessellations, and textures (huge, many, memfds) drawn as images and
 * textured meshes, at every antialiasing mode and fill rule, sometimes on a
 * wide layer or in a narrow clip. A request is a function of its seed and index only, so
 * that one can be built again alone to replay it.
 */
#ifndef GEN_H
#define GEN_H

#include <stddef.h>
#include <stdint.h>

enum gen_family {
	GEN_STROKE_POLYLINE,
	GEN_STROKE_SEGMENTS,
	GEN_LONG_SEGMENTS,
	GEN_FLAT_POLYGON,
	GEN_TALL_POLYGON,
	GEN_HUGE_POLYGON,
	GEN_TINY_POLYGON,
	GEN_MANY_CONTOURS,
	GEN_POLYGONS_BATCH,
	GEN_ZIGZAG,
	GEN_MESH,
	GEN_TESSELLATE,
	GEN_TEXTURE,
	GEN_FAMILY_COUNT
};

/* One generated request and the state requests before it, as a client writes them. */
struct gen_request {
	enum gen_family family;
	char what[400]; /* the family and its parameters, for messages */
	uint8_t *bytes; /* the messages, malloc'd */
	size_t len, cap;
	uint32_t messages; /* in bytes */
	/*
	 * A memfd the sender makes and passes (SCM_RIGHTS) with the message
	 * at bytes[memfd_at] (a TEXTURE_MEMFD); memfd_at -1: none.
	 */
	long memfd_at;
	uint64_t memfd_size; /* sparse: ftruncate()d, its pages never written */
	unsigned memfd_seals;
};

const char *gen_family_name(enum gen_family f);

/*
 * Build request index of seed for an output of width x height into r
 * (emptied first; zeroed before the first call): 0, or -ENOMEM.
 */
int gen_request(struct gen_request *r, uint64_t seed, uint64_t index, uint32_t width,
		uint32_t height);
void gen_request_finish(struct gen_request *r);

#endif
