/* A host program for the pygl_lighting shader pack in C: GLFW for the context, libepoxy as the GL
 * loader, no other library (the JSON and base64 readers are below).
 *
 *     pygl-lighting export SCENE --target glsl330 -o DIR
 *     cc -O2 -o glfw_host glfw_host.c $(pkg-config --cflags --libs glfw3 epoxy) -lm
 *     ./glfw_host DIR out.ppm 320 200        # needs a display; headless: xvfb-run -a ./glfw_host ...
 *
 * It draws what DIR/scene_data.json describes with DIR's shader pairs (their #defines already
 * written in) into an RGBA8 framebuffer and writes it as a binary PPM (RGB), by the contract in
 * shaders/README.md: attributes at fixed locations, the uniforms, the std140 light block at binding
 * 0 with the lights moved to eye space here, the maps on their texture units. */
#include <epoxy/gl.h>
#include <GLFW/glfw3.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- a minimal JSON reader (the subset scene_data.json uses: no escapes beyond \" and \\) ---- */

typedef enum { J_NULL, J_BOOL, J_NUM, J_STR, J_ARR, J_OBJ } JType;
typedef struct Json {
    JType type;
    double num;
    char *str;
    int count;
    struct Json *items;
    char **keys; /* for objects: keys[i] names items[i] */
} Json;

static void fail(const char *what, const char *detail) {
    fprintf(stderr, "glfw_host: %s%s%s\n", what, detail ? ": " : "", detail ? detail : "");
    exit(2);
}

static const char *skip(const char *p) { while (*p == ' ' || *p == '\n' || *p == '\r' || *p == '\t') p++; return p; }

static char *parse_string(const char **p) {
    size_t n = 0;
    char *out = malloc(strlen(++*p) + 1);
    while (**p && **p != '"') {
        if (**p == '\\') ++*p;
        out[n++] = *(*p)++;
    }
    if (**p != '"') fail("scene_data.json", "unterminated string");
    ++*p;
    out[n] = 0;
    return out;
}

static Json parse(const char **p);

static void append(Json *parent, Json item, char *key) {
    parent->items = realloc(parent->items, sizeof(Json) * (parent->count + 1));
    parent->keys = realloc(parent->keys, sizeof(char *) * (parent->count + 1));
    parent->items[parent->count] = item;
    parent->keys[parent->count++] = key;
}

static Json parse(const char **p) {
    Json v = {0};
    *p = skip(*p);
    if (**p == '{' || **p == '[') {
        char close = **p == '{' ? '}' : ']';
        v.type = **p == '{' ? J_OBJ : J_ARR;
        *p = skip(*p + 1);
        while (**p != close) {
            char *key = NULL;
            if (v.type == J_OBJ) {
                key = parse_string(p);
                *p = skip(*p);
                if (**p != ':') fail("scene_data.json", "expected ':'");
                ++*p;
            }
            append(&v, parse(p), key);
            *p = skip(*p);
            if (**p == ',') *p = skip(*p + 1);
            else if (**p != close) fail("scene_data.json", "expected ',' or a closing bracket");
        }
        ++*p;
    } else if (**p == '"') {
        v.type = J_STR;
        v.str = parse_string(p);
    } else if (!strncmp(*p, "true", 4) || !strncmp(*p, "false", 5)) {
        v.type = J_BOOL;
        v.num = **p == 't';
        *p += v.num ? 4 : 5;
    } else if (!strncmp(*p, "null", 4)) {
        *p += 4;
    } else {
        char *end;
        v.type = J_NUM;
        v.num = strtod(*p, &end);
        if (end == *p) fail("scene_data.json", "unexpected character");
        *p = end;
    }
    return v;
}

static const Json *get(const Json *object, const char *key) {
    for (int i = 0; i < object->count; i++)
        if (object->keys[i] && !strcmp(object->keys[i], key)) return &object->items[i];
    return NULL;
}

static const Json *need(const Json *object, const char *key) {
    const Json *v = get(object, key);
    if (!v) fail("scene_data.json: missing field", key);
    return v;
}

static void numbers(const Json *array, double *out, int count) {
    for (int i = 0; i < count; i++) out[i] = array->type == J_ARR ? array->items[i].num : array->num;
}

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) fail("cannot read", path);
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *text = malloc(size + 1);
    if (fread(text, 1, size, f) != (size_t)size) fail("cannot read", path);
    text[size] = 0;
    fclose(f);
    return text;
}

/* base64 -> bytes; *size gets the byte count. */
static unsigned char *base64(const char *text, size_t *size) {
    static const char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    size_t n = strlen(text);
    unsigned char *out = malloc(n / 4 * 3 + 3);
    size_t count = 0;
    unsigned bits = 0;
    int have = 0;
    for (size_t i = 0; i < n && text[i] != '='; i++) {
        const char *c = strchr(alphabet, text[i]);
        if (!c) continue;
        bits = (bits << 6) | (unsigned)(c - alphabet);
        if ((have += 6) >= 8) out[count++] = (unsigned char)(bits >> (have -= 8));
    }
    *size = count;
    return out;
}

/* ---- matrices: column-major 4x4 in double, rounded to float on upload ----------------------- */

static void normalize3(double v[3]) { double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); for (int i = 0; i < 3; i++) v[i] /= n; }
static void cross3(const double a[3], const double b[3], double out[3]) {
    out[0] = a[1] * b[2] - a[2] * b[1]; out[1] = a[2] * b[0] - a[0] * b[2]; out[2] = a[0] * b[1] - a[1] * b[0];
}
static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void look_at(const double eye[3], const double target[3], const double up[3], double m[16]) {
    double f[3] = {target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]}, s[3], u[3];
    normalize3(f);
    cross3(f, up, s); normalize3(s);
    cross3(s, f, u); normalize3(u);
    double cols[16] = {s[0], u[0], -f[0], 0, s[1], u[1], -f[1], 0, s[2], u[2], -f[2], 0,
                       -dot3(s, eye), -dot3(u, eye), dot3(f, eye), 1};
    memcpy(m, cols, sizeof cols);
}

static void perspective(double fov_y_deg, double aspect, double near, double far, double m[16]) {
    double ymax = near * tan(fov_y_deg * M_PI / 360.0), xmax = ymax * aspect;
    memset(m, 0, 16 * sizeof(double));
    m[0] = near / xmax; m[5] = near / ymax;
    m[10] = -(far + near) / (far - near); m[11] = -1; m[14] = -2.0 * far * near / (far - near);
}

static void multiply(const double a[16], const double b[16], double out[16]) {
    for (int c = 0; c < 4; c++)
        for (int r = 0; r < 4; r++) {
            out[c * 4 + r] = 0;
            for (int k = 0; k < 4; k++) out[c * 4 + r] += a[k * 4 + r] * b[c * 4 + k];
        }
}

/* The inverse transpose of m's upper 3x3 (column-major 3x3): its cofactors over its determinant. */
static void normal_matrix(const double m[16], double out[9]) {
    double a = m[0], b = m[4], c = m[8], d = m[1], e = m[5], f = m[9], g = m[2], h = m[6], i = m[10];
    double co[9] = {e * i - f * h, f * g - d * i, d * h - e * g, c * h - b * i, a * i - c * g, b * g - a * h,
                    b * f - c * e, c * d - a * f, a * e - b * d};
    double det = a * co[0] + b * co[1] + c * co[2];
    for (int col = 0; col < 3; col++)
        for (int row = 0; row < 3; row++) out[col * 3 + row] = co[row * 3 + col] / det;
}

static void rotate(const double m[16], const double v[3], double out[3]) {
    for (int r = 0; r < 3; r++) out[r] = m[r] * v[0] + m[4 + r] * v[1] + m[8 + r] * v[2];
}

/* ---- GL ---------------------------------------------------------------------------------------- */

static GLuint compile(GLenum type, const char *path) {
    char *source = read_file(path);
    GLuint shader = glCreateShader(type);
    glShaderSource(shader, 1, (const char *const *)&source, NULL);
    glCompileShader(shader);
    GLint ok;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) { char log[4096]; glGetShaderInfoLog(shader, sizeof log, NULL, log); fail(path, log); }
    free(source);
    return shader;
}

static GLenum gl_enum(const char *name) {
    static const struct { const char *name; GLenum value; } names[] = {
        {"NEAREST", GL_NEAREST}, {"LINEAR", GL_LINEAR}, {"REPEAT", GL_REPEAT}, {"CLAMP_TO_EDGE", GL_CLAMP_TO_EDGE},
        {"MIRRORED_REPEAT", GL_MIRRORED_REPEAT}, {"CLAMP_TO_BORDER", GL_CLAMP_TO_BORDER}};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) if (!strcmp(names[i].name, name)) return names[i].value;
    fail("unknown GL name", name);
    return 0;
}

/* One uniform from its values (in double), by the type the driver reports. */
static void set_uniform(GLint where, GLenum type, const double *values, const char *name) {
    float f[16];
    int count = type == GL_FLOAT_MAT4 ? 16 : type == GL_FLOAT_MAT3 ? 9 : type == GL_FLOAT_VEC4 ? 4 : 1;
    for (int i = 0; i < count; i++) f[i] = (float)values[i];
    switch (type) {
    case GL_FLOAT: glUniform1f(where, f[0]); break;
    case GL_FLOAT_VEC4: glUniform4fv(where, 1, f); break;
    case GL_INT: case GL_SAMPLER_2D: glUniform1i(where, (GLint)values[0]); break;
    case GL_FLOAT_MAT3: glUniformMatrix3fv(where, 1, GL_FALSE, f); break;
    case GL_FLOAT_MAT4: glUniformMatrix4fv(where, 1, GL_FALSE, f); break;
    default: fail("no upload for the type of uniform", name);
    }
}

static void draw_object(const char *folder, const Json *object, const Json *layout, const double view[16],
                        const double projection[16], GLuint light_buffer) {
    char path[4096];
    GLuint program = glCreateProgram();
    snprintf(path, sizeof path, "%s/%s", folder, need(need(object, "shaders"), "vert")->str);
    glAttachShader(program, compile(GL_VERTEX_SHADER, path));
    snprintf(path, sizeof path, "%s/%s", folder, need(need(object, "shaders"), "frag")->str);
    glAttachShader(program, compile(GL_FRAGMENT_SHADER, path));
    glLinkProgram(program);
    GLint ok;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) { char log[4096]; glGetProgramInfoLog(program, sizeof log, NULL, log); fail("link", log); }
    glUseProgram(program);

    double model[16], model_view[16], normal[9];
    numbers(need(object, "model"), model, 16);
    multiply(view, model, model_view);
    normal_matrix(model_view, normal);
    const Json *uniforms = need(object, "uniforms");
    GLint active;
    glGetProgramiv(program, GL_ACTIVE_UNIFORMS, &active);
    for (GLuint i = 0; i < (GLuint)active; i++) {
        char name[256];
        GLint size, block;
        GLenum type;
        glGetActiveUniform(program, i, sizeof name, NULL, &size, &type, name);
        glGetActiveUniformsiv(program, 1, &i, GL_UNIFORM_BLOCK_INDEX, &block);
        if (block != -1) continue; /* a member of the light block */
        double values[16];
        if (!strcmp(name, "u_model_view")) memcpy(values, model_view, sizeof model_view);
        else if (!strcmp(name, "u_projection")) memcpy(values, projection, 16 * sizeof(double));
        else if (!strcmp(name, "u_normal_matrix")) memcpy(values, normal, sizeof normal);
        else {
            const Json *value = get(uniforms, name);
            if (!value) fail("no value for uniform", name);
            numbers(value, values, value->type == J_ARR ? value->count : 1);
        }
        set_uniform(glGetUniformLocation(program, name), type, values, name);
    }

    const Json *lights = need(object, "lights");
    if (lights->count) { /* u_light[]: std140, each light moved to eye space by the view */
        int stride = (int)need(layout, "stride")->num;
        float *block = calloc(stride / 4 * lights->count, sizeof(float));
        const Json *fields = need(layout, "fields");
        for (int l = 0; l < lights->count; l++) {
            const Json *light = &lights->items[l];
            double vector[3], eye[4], spot[3], direction[3];
            numbers(need(light, "vector"), vector, 3);
            rotate(view, vector, eye);
            int directional = !strcmp(need(light, "type")->str, "directional");
            if (directional) normalize3(eye);
            else for (int r = 0; r < 3; r++) eye[r] += view[12 + r];
            eye[3] = directional ? 0.0 : 1.0;
            numbers(need(light, "spot_direction"), spot, 3);
            rotate(view, spot, direction);
            normalize3(direction);
            for (int f = 0; f < fields->count; f++) {
                const Json *field = &fields->items[f];
                const char *name = need(field, "name")->str;
                int components = (int)need(field, "components")->num;
                double values[4];
                if (!strcmp(name, "position")) memcpy(values, eye, sizeof eye);
                else if (!strcmp(name, "spotDirection")) memcpy(values, direction, sizeof direction);
                else numbers(need(need(light, "fields"), name), values, components);
                for (int c = 0; c < components; c++)
                    block[(l * stride + (int)need(field, "offset")->num) / 4 + c] = (float)values[c];
            }
        }
        glBindBuffer(GL_UNIFORM_BUFFER, light_buffer);
        glBufferData(GL_UNIFORM_BUFFER, stride * lights->count, block, GL_DYNAMIC_DRAW);
        GLuint binding = (GLuint)need(layout, "binding")->num;
        glUniformBlockBinding(program, glGetUniformBlockIndex(program, need(layout, "block")->str), binding);
        glBindBufferBase(GL_UNIFORM_BUFFER, binding, light_buffer);
        free(block);
    }

    const Json *maps = need(object, "maps");
    for (int m = 0; m < maps->count; m++) { /* float32 texels, row 0 the image's bottom row */
        const Json *map = &maps->items[m];
        size_t size;
        unsigned char *texels = base64(need(map, "texels")->str, &size);
        GLuint texture;
        glGenTextures(1, &texture);
        glActiveTexture(GL_TEXTURE0 + (GLenum)need(map, "unit")->num);
        glBindTexture(GL_TEXTURE_2D, texture);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, (GLsizei)need(map, "width")->num, (GLsizei)need(map, "height")->num,
                     0, GL_RGBA, GL_FLOAT, texels);
        GLenum filter = gl_enum(need(map, "filter")->str);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, (GLint)filter);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, (GLint)filter);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, (GLint)gl_enum(need(map, "wrap")->items[0].str));
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, (GLint)gl_enum(need(map, "wrap")->items[1].str));
        double border[4];
        float border_f[4];
        numbers(need(map, "border_color"), border, 4);
        for (int c = 0; c < 4; c++) border_f[c] = (float)border[c];
        glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, border_f);
        free(texels);
    }

    GLuint vao;
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    GLsizei count = 0;
    const Json *attributes = need(object, "attributes");
    for (int a = 0; a < attributes->count; a++) { /* de-indexed: three vertices a triangle */
        const Json *attribute = &attributes->items[a];
        size_t size;
        unsigned char *data = base64(need(attribute, "data")->str, &size);
        int components = (int)need(attribute, "components")->num;
        GLuint location = (GLuint)need(attribute, "location")->num, buffer;
        glGenBuffers(1, &buffer);
        glBindBuffer(GL_ARRAY_BUFFER, buffer);
        glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)size, data, GL_STATIC_DRAW);
        glEnableVertexAttribArray(location);
        glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, 0, NULL);
        count = (GLsizei)(size / sizeof(float) / components);
        free(data);
    }
    if (need(object, "cull_back_faces")->num) glEnable(GL_CULL_FACE); else glDisable(GL_CULL_FACE);
    glDrawArrays(GL_TRIANGLES, 0, count);
}

int main(int argc, char **argv) {
    if (argc != 5) fail("usage: glfw_host DIR OUT.ppm WIDTH HEIGHT", NULL);
    const char *folder = argv[1];
    int width = atoi(argv[3]), height = atoi(argv[4]);
    char path[4096];
    snprintf(path, sizeof path, "%s/scene_data.json", folder);
    char *text = read_file(path);
    const char *cursor = text;
    Json scene = parse(&cursor);

    if (!glfwInit()) fail("glfwInit failed (no display? try xvfb-run)", NULL);
    glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    GLFWwindow *window = glfwCreateWindow(width, height, "pygl_lighting host", NULL, NULL);
    if (!window) fail("cannot create a GL 3.3 core context", NULL);
    glfwMakeContextCurrent(window);

    GLuint framebuffer, color, depth, light_buffer; /* an RGBA8 target of its own, whatever the window has */
    glGenFramebuffers(1, &framebuffer);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glGenRenderbuffers(1, &color);
    glBindRenderbuffer(GL_RENDERBUFFER, color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    glGenBuffers(1, &light_buffer);
    glViewport(0, 0, width, height);
    double background[4];
    numbers(need(&scene, "background"), background, 4);
    glClearColor((float)background[0], (float)background[1], (float)background[2], (float)background[3]);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);

    const Json *camera = need(&scene, "camera");
    double eye[3], target[3], up[3], view[16], projection[16];
    numbers(need(camera, "eye"), eye, 3);
    numbers(need(camera, "target"), target, 3);
    numbers(need(camera, "up"), up, 3);
    look_at(eye, target, up, view);
    perspective(need(camera, "fov_y_deg")->num, (double)width / height, need(camera, "near")->num,
                need(camera, "far")->num, projection);
    const Json *objects = need(&scene, "objects");
    for (int i = 0; i < objects->count; i++)
        draw_object(folder, &objects->items[i], need(&scene, "light_block"), view, projection, light_buffer);

    unsigned char *pixels = malloc((size_t)width * height * 4);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
    if (glGetError() != GL_NO_ERROR) fail("a GL error occurred", NULL);
    FILE *out = fopen(argv[2], "wb");
    if (!out) fail("cannot write", argv[2]);
    fprintf(out, "P6\n%d %d\n255\n", width, height);
    for (int y = height - 1; y >= 0; y--) /* top row first */
        for (int x = 0; x < width; x++) fwrite(&pixels[((size_t)y * width + x) * 4], 1, 3, out);
    fclose(out);
    glfwTerminate();
    return 0;
}
