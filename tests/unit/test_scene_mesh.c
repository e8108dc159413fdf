// SPDX-License-Identifier: MIT
/*
 * rasterctl's scene parser for meshes, depth, buffers, the fill method and
 * tessellation (client/rasterctl/SCENE.md): each command parsed to the
 * values the format defines, each mistake refused with a reason, and an
 * unknown name answered with the names that are known.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "scene_line.h"

static void test_depth(void)
{
	static const char *const funcs[] = {"never",   "less",	   "lequal",   "equal",
					    "greater", "gequal", "notequal", "always"};
	char line[64];

	CHECK(parse("depth on") == 1 && cmd.op == SCENE_DEPTH && cmd.u.depth.enable &&
		      cmd.u.depth.func == RD_DEPTH_LESS && cmd.u.depth.write,
	      "on: less, write");
	CHECK(parse("depth off") == 1 && !cmd.u.depth.enable, "off");
	CHECK(parse("depth on nowrite") == 1 && cmd.u.depth.func == RD_DEPTH_LESS &&
		      !cmd.u.depth.write,
	      "on nowrite");
	for (int f = 0; f < 8; f++) {
		snprintf(line, sizeof(line), "depth on %s write", funcs[f]);
		CHECK(parse(line) == 1 && cmd.u.depth.func == (enum rd_depth_func)f &&
			      cmd.u.depth.write,
		      "%s", line);
	}
	CHECK(refused_because("depth on lesser", "never less lequal"), "unknown function: %s", why);
	CHECK(refused_because("depth on less sometimes", "(valid: write nowrite)"), "third word: %s", why);
	CHECK(refused_because("depth maybe", "(valid: on off)"), "%s", why);
	CHECK(refused_because("depth", "arguments"), "no argument: %s", why);
	CHECK(refused_because("depth on less write more", "arguments"), "four: %s", why);
}

static void test_clear_depth_free_buffers_method(void)
{
	CHECK(parse("cleardepth -0.25") == 1 && cmd.op == SCENE_CLEAR_DEPTH && cmd.u.z == -0.25f,
	      "cleardepth");
	CHECK(refused_because("cleardepth nan", "finite"), "NaN: %s", why);
	CHECK(refused_because("cleardepth 1e39", "finite"), "beyond float: %s", why);
	CHECK(refused_because("cleardepth", "arguments"), "none: %s", why);
	CHECK(parse("freebuffers depth") == 1 && cmd.op == SCENE_FREE_BUFFERS &&
		      cmd.u.buffers == RD_BUFFER_DEPTH,
	      "freebuffers depth");
	CHECK(refused_because("freebuffers colour", "(valid: depth stencil mask accum all)"),
	      "unknown buffer: %s", why);
	CHECK(refused_because("freebuffers", "depth"), "none: %s", why);
	CHECK(parse("method scanline") == 1 && cmd.op == SCENE_METHOD &&
		      cmd.u.method == RD_METHOD_SCANLINE,
	      "scanline");
	CHECK(parse("method tessellate") == 1 && cmd.u.method == RD_METHOD_TESSELLATE,
	      "tessellate");
	CHECK(refused_because("method spans", "scanline tessellate"), "unknown method: %s", why);
}

static void test_mesh_vertices(void)
{
	CHECK(parse("mesh list 0,0 10.5,0 0,1e3") == 1 && cmd.op == SCENE_MESH &&
		      cmd.u.mesh.topology == RD_TRIANGLES && cmd.u.mesh.attrs == 0 &&
		      cmd.nvertices == 3 && !cmd.indices && cmd.vertices[1].x == 10.5 &&
		      cmd.vertices[2].y == 1000 && cmd.vertices[2].w == 1,
	      "plain list: %s", why);
	CHECK(parse("mesh list 0,0,0.5 1,0,-2 0,1,10000030.5") == 1 &&
		      cmd.u.mesh.attrs == RD_VERTEX_Z && cmd.vertices[1].z == -2 &&
		      cmd.vertices[2].z == 10000030.5,
	      "z, as a double: %s", why);
	CHECK(parse("mesh fan 0,0,0xff0000 1,0,0x80112233 0,1,0x00000000 1,1,0xffffff") == 1 &&
		      cmd.u.mesh.topology == RD_TRIANGLE_FAN &&
		      cmd.u.mesh.attrs == RD_VERTEX_COLOR && cmd.nvertices == 4 &&
		      cmd.vertices[0].color == 0xffff0000 && cmd.vertices[1].color == 0x80112233 &&
		      cmd.vertices[2].color == 0,
	      "colours: %s", why);
	CHECK(parse("mesh strip 0,0,1,0xff0000ff 1,0,2,0xff00ff00 0,1,3,0xffff0000") == 1 &&
		      cmd.u.mesh.topology == RD_TRIANGLE_STRIP &&
		      cmd.u.mesh.attrs == (RD_VERTEX_Z | RD_VERTEX_COLOR) &&
		      cmd.vertices[2].z == 3 && cmd.vertices[2].color == 0xffff0000,
	      "z and colour: %s", why);
	CHECK(refused_because("mesh list 0,0 1,0,5 0,1", "other fields"), "mixed fields: %s", why);
	CHECK(refused_because("mesh list 0,0,0xff0000 1,0 0,1", "other fields"), "mixed colour: %s", why);
	static const char *const bad[] = {
		"1", "1,2,3,4,5", "1,,2", ",1,2", "1,2,", "1,2,0x12", "1,2,0xff0000,3", "a,b",
		"1,2,nan", "1,inf",
	};
	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		char line[64];

		snprintf(line, sizeof(line), "mesh strip 0,0 1,1 %s", bad[i]);
		CHECK(refused_because(line, "not a vertex"), "'%s': %s", bad[i], why);
	}
	CHECK(refused_because("mesh list 0,0 1,0 0,1 1,1", "3 vertices per triangle"), "4: %s", why);
	CHECK(parse("mesh strip 0,0 1,0 0,1 1,1") == 1, "a strip of 4");
	CHECK(refused_because("mesh hexagon 0,0 1,0 0,1", "list strip fan"), "topology: %s", why);
	CHECK(refused_because("mesh", "list strip fan"), "nothing: %s", why);
	CHECK(refused_because("mesh list", "vertices"), "no vertices: %s", why);
}

static void test_mesh_indices(void)
{
	CHECK(parse("mesh list 0,0 1,0 0,1 1,1 | 0 1 2 2 1 3") == 1 && cmd.nvertices == 4 &&
		      cmd.nindices == 6 && cmd.indices[5] == 3 && cmd.indices[3] == 2,
	      "indexed list: %s", why);
	CHECK(parse("mesh strip 0,0 1,0 0,1|0 1 2 0x0") == 1 && cmd.nindices == 4 &&
		      cmd.indices[3] == 0,
	      "'|' without blanks, hex index: %s", why);
	CHECK(refused_because("mesh list 0,0 1,0 0,1 | 0 1 3", "index 3"), "out of range: %s", why);
	CHECK(refused_because("mesh list 0,0 1,0 0,1 | 0 1 2 0", "3 indices per triangle"), "%s", why);
	CHECK(refused_because("mesh list 0,0 1,0 0,1 | 0 1 -2", "not an index"), "negative: %s", why);
	CHECK(refused_because("mesh list 0,0 1,0 0,1 |", "indices"), "none after '|': %s", why);
	CHECK(refused_because("mesh list 0,0 1,0 0,1 | 0 1 | 2", "not an index"), "two bars: %s", why);
}

static void test_triangle(void)
{
	CHECK(parse("triangle 0 0 0xff0000 10 0 0x8000ff00 0 10.25 0xff0000ff") == 1 &&
		      cmd.op == SCENE_MESH && cmd.u.mesh.topology == RD_TRIANGLES &&
		      cmd.u.mesh.attrs == RD_VERTEX_COLOR && cmd.nvertices == 3 && !cmd.indices &&
		      cmd.vertices[0].color == 0xffff0000 && cmd.vertices[1].color == 0x8000ff00 &&
		      cmd.vertices[2].y == 10.25 && cmd.vertices[1].w == 1,
	      "a Gouraud triangle: %s", why);
	CHECK(refused_because("triangle 0 0 0xff0000 10 0 0x00ff00 0 10", "arguments"), "8: %s", why);
	CHECK(refused_because("triangle 0 0 red 10 0 0x00ff00 0 10 0xff", "colour"), "%s", why);
	CHECK(refused_because("triangle 0 x 0xff0000 10 0 0x00ff00 0 10 0x0000ff", "corner 0"), "%s",
	      why);
}

static void test_tessellate(void)
{
	CHECK(parse("tessellate 0 0 10 0 10 10 0 10 | 2 2 4 2 4 4") == 1 &&
		      cmd.op == SCENE_TESSELLATE && cmd.ncontours == 2 && cmd.counts[0] == 4 &&
		      cmd.counts[1] == 3 && cmd.npts == 7 && cmd.pts[6].y == 4,
	      "two contours: %s", why);
	CHECK(refused_because("tessellate 0 0 10", "even"), "odd numbers: %s", why);
	CHECK(scene_is_command("tessellate") && scene_is_command("mesh") &&
		      scene_is_command("triangle") && scene_is_command("depth") &&
		      scene_is_command("cleardepth") && scene_is_command("freebuffers") &&
		      scene_is_command("method"),
	      "the new commands are commands");
	CHECK(scene_is_argument((const char *const[]){"method", "tessellate"}, 1) &&
		      scene_is_argument((const char *const[]){"freebuffers", "depth"}, 1),
	      "the names that are commands too are arguments after method and freebuffers");
	CHECK(!scene_is_argument((const char *const[]){"method", "depth"}, 1) &&
		      !scene_is_argument((const char *const[]){"color", "depth"}, 1) &&
		      !scene_is_argument((const char *const[]){"freebuffers", "tessellate"}, 1),
	      "but no other command's");
}

int main(void)
{
	RUN(test_depth);
	RUN(test_clear_depth_free_buffers_method);
	RUN(test_mesh_vertices);
	RUN(test_mesh_indices);
	RUN(test_triangle);
	RUN(test_tessellate);
	scene_cmd_finish(&cmd);
	return check_done();
}
