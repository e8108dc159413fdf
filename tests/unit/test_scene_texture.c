// SPDX-License-Identifier: MIT
/*
 * rasterctl's scene parser for images, textures, textured meshes and blend
 * operators (client/rasterctl/SCENE.md): each command parsed to the values
 * the format defines (the file named, the defaults filled in), each mistake
 * refused with a reason, an unknown name answered with the names known,
 * and the texture id `image` uses kept from `texture`.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "scene_line.h"

/* Refused with a reason that mentions word, and nothing left owned. */
static bool refused(const char *text, const char *word)
{
	return refused_because(text, word) && !cmd.file && !cmd.vertices;
}

static void test_blend(void)
{
	static const char *const ops[] = {"src-over", "src",    "add",
					  "multiply", "screen", "dst-out"};
	char line[64];

	for (int i = 0; i < 6; i++) {
		snprintf(line, sizeof(line), "blend %s", ops[i]);
		CHECK(parse(line) == 1 && cmd.op == SCENE_BLEND && cmd.u.blend == (enum rd_blend)i,
		      "%s", line);
	}
	CHECK(refused("blend over", "src-over src add multiply screen dst-out"),
	      "unknown, the list whole: %s", why);
	CHECK(refused("blend", "arguments"), "none: %s", why);
	CHECK(refused("blend add add", "arguments"), "two: %s", why);
}

static void test_image(void)
{
	CHECK(parse("image pic.png 10 -20.5") == 1 && cmd.op == SCENE_IMAGE &&
		      !strcmp(cmd.file, "pic.png") && cmd.u.image.x == 10 &&
		      cmd.u.image.y == -20.5 && !cmd.u.image.sized &&
		      cmd.u.image.filter == RD_FILTER_BILINEAR,
	      "its own size, bilinear: %s", why);
	CHECK(parse("image dir/a.png 0.1 2 30 40.25 nearest") == 1 &&
		      !strcmp(cmd.file, "dir/a.png") && cmd.u.image.x == 0.1 && cmd.u.image.sized &&
		      cmd.u.image.w == 30 && cmd.u.image.h == 40.25 &&
		      cmd.u.image.filter == RD_FILTER_NEAREST,
	      "a rectangle, nearest; coordinates as doubles: %s", why);
	CHECK(parse("image a.png 1 2 --filter trilinear") == 1 && !cmd.u.image.sized &&
		      cmd.u.image.filter == RD_FILTER_TRILINEAR,
	      "--filter, as on the command line: %s", why);
	CHECK(parse("image a.png 1 2 3 4 --filter bilinear") == 1 && cmd.u.image.sized &&
		      cmd.u.image.w == 3 && cmd.u.image.filter == RD_FILTER_BILINEAR,
	      "a rectangle and --filter: %s", why);
	CHECK(parse("image 5 1 2") == 1 && !strcmp(cmd.file, "5") && cmd.u.image.y == 2,
	      "a file named by a number: %s", why);
	CHECK(refused("image a.png 0 0 0 1", "> 0"), "0 wide, which the daemon refuses: %s", why);
	CHECK(refused("image a.png 0 0 1 0", "> 0"), "0 high: %s", why);
	CHECK(refused("image a.png 1 2 linear", "nearest bilinear trilinear"), "%s", why);
	CHECK(refused("image a.png 1 2 --filter", "unknown filter '' (valid: nearest bilinear trilinear)"), "%s", why);
	CHECK(refused("image a.png 1 2 --filter nearest bilinear", "'--filter'"), "two filters: %s",
	      why);
	CHECK(refused("image a.png 1", "expected FILE X Y"), "one number: %s", why);
	CHECK(refused("image a.png 1 2 3", "expected FILE X Y"), "three: %s", why);
	CHECK(refused("image a.png 1 2 3 4 5", "expected FILE X Y"), "five: %s", why);
	CHECK(refused("image", "expected FILE X Y"), "nothing: %s", why);
	CHECK(refused("image a.png 1 2 -3 4", "> 0"), "negative width: %s", why);
	CHECK(refused("image a.png 1 2 3 -0.5", "> 0"), "negative height: %s", why);
	CHECK(refused("image a.png 1 inf", "finite"), "Inf: %s", why);
	CHECK(refused("image a.png 1 2 3 nan", "finite"), "NaN: %s", why);
	CHECK(refused("image a.png 1 2 1e999 4", "finite"), "past double: %s", why);
	CHECK(refused("image a.png x 2", "finite"), "a word: %s", why);
	CHECK(scene_is_argument((const char *const[]){"image", "clear"}, 1) &&
		      scene_is_argument((const char *const[]){"image", "present"}, 1),
	      "image's first word is its file, whatever it is called");
	CHECK(!scene_is_argument((const char *const[]){"texture", "clear"}, 1),
	      "texture's first word is its id");
}

static void test_texture_commands(void)
{
	CHECK(parse("texture 1 a.png") == 1 && cmd.op == SCENE_TEXTURE && cmd.u.texture.id == 1 &&
		      !strcmp(cmd.file, "a.png"),
	      "texture: %s", why);
	CHECK(parse("texture 0xfffffffe b.png") == 1 && cmd.u.texture.id == 0xfffffffeu,
	      "the largest id: %s", why);
	CHECK(refused("texture 0xffffffff b.png", "1 .. 4294967294"), "image's id: %s", why);
	CHECK(refused("texture 0 b.png", "1 .. 4294967294"), "id 0: %s", why);
	CHECK(refused("texture none b.png", "1 .. 4294967294"), "none: %s", why);
	CHECK(refused("texture -1 b.png", "1 .. 4294967294"), "negative: %s", why);
	CHECK(refused("texture 1", "arguments"), "no file: %s", why);
	CHECK(refused("texture 1 a.png b.png", "arguments"), "two files: %s", why);
	CHECK(parse("texture-use 3") == 1 && cmd.op == SCENE_TEXTURE_USE && cmd.u.texture.id == 3 &&
		      cmd.u.texture.filter == RD_FILTER_BILINEAR &&
		      cmd.u.texture.wrap_u == RD_WRAP_CLAMP && cmd.u.texture.wrap_v == RD_WRAP_CLAMP,
	      "bilinear, clamp: %s", why);
	CHECK(parse("texture-use 3 trilinear repeat") == 1 &&
		      cmd.u.texture.filter == RD_FILTER_TRILINEAR &&
		      cmd.u.texture.wrap_u == RD_WRAP_REPEAT && cmd.u.texture.wrap_v == RD_WRAP_REPEAT,
	      "one wrap for both: %s", why);
	CHECK(parse("texture-use 3 nearest mirror clamp") == 1 &&
		      cmd.u.texture.filter == RD_FILTER_NEAREST &&
		      cmd.u.texture.wrap_u == RD_WRAP_MIRROR && cmd.u.texture.wrap_v == RD_WRAP_CLAMP,
	      "two wraps: %s", why);
	CHECK(parse("texture-use none") == 1 && cmd.u.texture.id == 0, "none: %s", why);
	CHECK(parse("texture-use 0") == 1 && cmd.u.texture.id == 0, "0: %s", why);
	CHECK(refused("texture-use 3 cubic", "nearest bilinear trilinear"), "%s", why);
	CHECK(refused("texture-use 3 nearest wrap", "clamp repeat mirror"), "%s", why);
	CHECK(refused("texture-use 3 nearest clamp tile", "clamp repeat mirror"), "%s", why);
	CHECK(refused("texture-use 3 nearest clamp clamp clamp", "arguments"), "%s", why);
	CHECK(refused("texture-use 0xffffffff", "or none"), "image's id: %s", why);
	CHECK(parse("texture-free 9") == 1 && cmd.op == SCENE_TEXTURE_FREE && cmd.u.texture.id == 9,
	      "texture-free: %s", why);
	CHECK(refused("texture-free 0", "1 .. 4294967294"), "%s", why);
	CHECK(refused("texture-free", "arguments"), "%s", why);
	CHECK(scene_is_command("blend") && scene_is_command("image") &&
		      scene_is_command("texture") && scene_is_command("texture-use") &&
		      scene_is_command("texture-free"),
	      "the new commands are commands");
}

static void test_mesh_uv(void)
{
	CHECK(parse("mesh list 0,0@0,0 10,0@1,0 0,10.5@0,1.25") == 1 &&
		      cmd.u.mesh.attrs == RD_VERTEX_UV && cmd.nvertices == 3 &&
		      cmd.vertices[1].u == 1 && cmd.vertices[1].v == 0 &&
		      cmd.vertices[2].y == 10.5 && cmd.vertices[2].v == 1.25,
	      "uv: %s", why);
	CHECK(parse("mesh strip 0,0,2,0xff0000@0.5,0.25 1,0,3,0x00ff00@-1,2 0,1,4,0x0000ff@0.1,1e3") ==
			      1 &&
		      cmd.u.mesh.attrs == (RD_VERTEX_Z | RD_VERTEX_COLOR | RD_VERTEX_UV) &&
		      cmd.vertices[0].z == 2 && cmd.vertices[0].color == 0xffff0000 &&
		      cmd.vertices[0].u == 0.5 && cmd.vertices[0].v == 0.25 &&
		      cmd.vertices[2].u == 0.1 && cmd.vertices[2].v == 1000,
	      "z, colour and uv: %s", why);
	CHECK(refused("mesh list 0,0@0,0 1,0 0,1@0,1", "other fields"), "one without: %s", why);
	static const char *const bad[] = {"1,2@", "1,2@3", "1,2@3,", "1,2@,3", "1,2@3,4,5",
					  "1,2@a,b", "1,2@nan,0", "@1,2", "1,2@3@4,5", "1,2@3,4@"};
	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		char line[64];

		snprintf(line, sizeof(line), "mesh strip 0,0@0,0 1,1@0,0 %s", bad[i]);
		CHECK(refused(line, "not a vertex X,Y[,Z][,COLOR][@U,V]"), "'%s': %s", bad[i], why);
	}
}

int main(void)
{
	RUN(test_blend);
	RUN(test_image);
	RUN(test_texture_commands);
	RUN(test_mesh_uv);
	scene_cmd_finish(&cmd);
	return check_done();
}
