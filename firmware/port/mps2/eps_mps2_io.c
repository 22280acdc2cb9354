/*
 * eps_mps2_io.c - the console and the exit status of the mps2 port, by semihosting
 * (eps_port_mps2.h): the debugger or QEMU on the host carries them out.
 */
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "eps_mps2_cpu.h"
#include "eps_port_mps2.h"

/* semihosting operations and the reason code of a normal exit (Arm semihosting v2.0) */
#define MPS2_SYS_WRITE0 0x04u
#define MPS2_SYS_EXIT_EXTENDED 0x20u
#define MPS2_ADP_STOPPED_APPLICATION_EXIT 0x20026u

#define MPS2_OUT_SIZE 128u

/* one piece of console output, sent when full and at the end of each printf */
typedef struct {
    char text[MPS2_OUT_SIZE];
    uint32_t len;
} mps2_out_t;

static void out_flush(mps2_out_t *o)
{
    if (o->len > 0u) {
        o->text[o->len] = '\0';
        (void)eps_mps2_semihost(MPS2_SYS_WRITE0, o->text);
        o->len = 0u;
    }
}

static void out_char(mps2_out_t *o, char c)
{
    if (o->len >= (MPS2_OUT_SIZE - 1u)) {
        out_flush(o);
    }
    o->text[o->len] = c;
    o->len++;
}

static void out_repeat(mps2_out_t *o, char c, uint32_t n)
{
    for (uint32_t i = 0u; i < n; i++) {
        out_char(o, c);
    }
}

/* the flags and the width of one conversion */
typedef struct {
    bool left;      /* flag '-' */
    bool zero;      /* flag '0' */
    bool alt;       /* flag '#': 0x before a hexadecimal number that is not 0 */
    uint32_t width; /* minimum field width */
} mps2_spec_t;

static uint32_t text_len(const char *s)
{
    uint32_t n = 0u;
    while (s[n] != '\0') {
        n++;
    }
    return n;
}

/* prefix (a sign, 0x or "") and the len characters of s, padded to the width */
static void out_field(mps2_out_t *o, const mps2_spec_t *spec, const char *prefix, const char *s,
                      uint32_t len)
{
    const uint32_t prefix_len = text_len(prefix);
    const uint32_t total = len + prefix_len;
    const uint32_t pad = (spec->width > total) ? (spec->width - total) : 0u;
    if (!spec->left && !spec->zero) {
        out_repeat(o, ' ', pad);
    }
    for (uint32_t i = 0u; i < prefix_len; i++) {
        out_char(o, prefix[i]);
    }
    if (!spec->left && spec->zero) {
        out_repeat(o, '0', pad);
    }
    for (uint32_t i = 0u; i < len; i++) {
        out_char(o, s[i]);
    }
    if (spec->left) {
        out_repeat(o, ' ', pad);
    }
}

#define MPS2_DIGITS_MAX 24u /* 22 octal digits would do for 64 bits; only 10 and 16 are used */

static void out_unsigned(mps2_out_t *o, const mps2_spec_t *spec, const char *prefix, uint64_t v,
                         uint32_t base, bool upper)
{
    static const char lower_digits[] = "0123456789abcdef";
    static const char upper_digits[] = "0123456789ABCDEF";
    const char *digits = upper ? upper_digits : lower_digits;
    char buf[MPS2_DIGITS_MAX];
    uint32_t first = MPS2_DIGITS_MAX; /* the digits are buf[first..], written from the end */
    uint64_t rest = v;
    do {
        first--;
        buf[first] = digits[rest % base];
        rest /= base;
    } while (rest != 0u);
    const char *p = prefix;
    if ((base == 16u) && spec->alt && (v != 0u)) {
        p = upper ? "0X" : "0x";
    }
    out_field(o, spec, p, &buf[first], MPS2_DIGITS_MAX - first);
}

/* The size of an argument: the length modifiers map to the standard type of that size (size_t,
 * ptrdiff_t and intmax_t are one of them: the first of int, long, long long that fits). */
typedef enum { LEN_INT, LEN_LONG, LEN_LLONG } mps2_len_t;

static mps2_len_t len_of_size(size_t bytes)
{
    mps2_len_t len = LEN_LLONG;
    if (bytes == sizeof(int)) {
        len = LEN_INT;
    } else if (bytes == sizeof(long)) {
        len = LEN_LONG;
    } else {
        /* long long */
    }
    return len;
}

/* one argument of each type (one function each: the types differ, the code would not) */
static uint64_t arg_uint(va_list *ap)
{
    return va_arg(*ap, unsigned int);
}

static uint64_t arg_ulong(va_list *ap)
{
    return va_arg(*ap, unsigned long);
}

static uint64_t arg_ullong(va_list *ap)
{
    return va_arg(*ap, unsigned long long);
}

static int64_t arg_int(va_list *ap)
{
    return va_arg(*ap, int);
}

static int64_t arg_long(va_list *ap)
{
    return va_arg(*ap, long);
}

static int64_t arg_llong(va_list *ap)
{
    return va_arg(*ap, long long);
}

static uint64_t arg_unsigned(va_list *ap, mps2_len_t len)
{
    uint64_t v;
    switch (len) {
    case LEN_LONG:
        v = arg_ulong(ap);
        break;
    case LEN_LLONG:
        v = arg_ullong(ap);
        break;
    default:
        v = arg_uint(ap);
        break;
    }
    return v;
}

static int64_t arg_signed(va_list *ap, mps2_len_t len)
{
    int64_t v;
    switch (len) {
    case LEN_LONG:
        v = arg_long(ap);
        break;
    case LEN_LLONG:
        v = arg_llong(ap);
        break;
    default:
        v = arg_int(ap);
        break;
    }
    return v;
}

/* the flags, width and length modifier after a '%': returns where the conversion letter is */
static const char *parse_spec(const char *fmt, mps2_spec_t *spec, mps2_len_t *len)
{
    const char *f = fmt;
    while ((*f == '-') || (*f == '0') || (*f == '#')) {
        if (*f == '-') {
            spec->left = true;
        } else if (*f == '0') {
            spec->zero = true;
        } else {
            spec->alt = true;
        }
        f++;
    }
    while ((*f >= '0') && (*f <= '9')) {
        spec->width = (spec->width * 10u) + (uint32_t)(*f - '0');
        f++;
    }
    *len = LEN_INT; /* hh and h too: char and short arrive as int */
    if ((*f == 'h') || (*f == 'l')) {
        const char m = *f;
        f++;
        if (*f == m) {
            *len = (m == 'l') ? LEN_LLONG : LEN_INT;
            f++;
        } else {
            *len = (m == 'l') ? LEN_LONG : LEN_INT;
        }
    } else if ((*f == 'z') || (*f == 't')) {
        *len = len_of_size(sizeof(size_t));
        f++;
    } else if (*f == 'j') {
        *len = len_of_size(sizeof(intmax_t));
        f++;
    } else {
        /* no length modifier */
    }
    return f;
}

/* one conversion: conv is its letter */
static void out_conversion(mps2_out_t *o, const mps2_spec_t *spec, mps2_len_t len, char conv,
                           va_list *ap)
{
    switch (conv) {
    case 'd':
    case 'i': {
        const int64_t v = arg_signed(ap, len);
        /* the magnitude as unsigned: well defined for INT64_MIN too */
        const uint64_t mag = (v < 0) ? (0u - (uint64_t)v) : (uint64_t)v;
        out_unsigned(o, spec, (v < 0) ? "-" : "", mag, 10u, false);
        break;
    }
    case 'u':
        out_unsigned(o, spec, "", arg_unsigned(ap, len), 10u, false);
        break;
    case 'x':
        out_unsigned(o, spec, "", arg_unsigned(ap, len), 16u, false);
        break;
    case 'X':
        out_unsigned(o, spec, "", arg_unsigned(ap, len), 16u, true);
        break;
    case 'p':
        out_unsigned(o, spec, "0x", (uint64_t)(uintptr_t)va_arg(*ap, void *), 16u, false);
        break;
    case 'c': {
        const char c = (char)va_arg(*ap, int);
        out_field(o, spec, "", &c, 1u);
        break;
    }
    case 's': {
        const char *s = va_arg(*ap, const char *);
        if (s == NULL) {
            s = "(null)";
        }
        out_field(o, spec, "", s, text_len(s));
        break;
    }
    default: /* '%' and anything unknown: the character itself */
        out_char(o, conv);
        break;
    }
}

void eps_mps2_vprintf(const char *fmt, va_list ap)
{
    mps2_out_t o;
    o.len = 0u;
    va_list args;
    va_copy(args, ap); /* a va_list of our own to pass on by address */
    const char *f = fmt;
    while (*f != '\0') {
        if (*f != '%') {
            out_char(&o, *f);
            f++;
        } else {
            mps2_spec_t spec = {false, false, false, 0u};
            mps2_len_t len;
            f = parse_spec(&f[1], &spec, &len);
            if (*f == '\0') {
                break;
            }
            out_conversion(&o, &spec, len, *f, &args);
            f++;
        }
    }
    va_end(args);
    out_flush(&o);
}

void eps_mps2_printf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    eps_mps2_vprintf(fmt, ap);
    va_end(ap);
}

void eps_mps2_puts(const char *s)
{
    (void)eps_mps2_semihost(MPS2_SYS_WRITE0, s);
}

void eps_mps2_exit(int32_t status)
{
    const uint32_t block[2] = {MPS2_ADP_STOPPED_APPLICATION_EXIT, (uint32_t)status};
    (void)eps_mps2_semihost(MPS2_SYS_EXIT_EXTENDED, block);
    for (;;) {
        eps_mps2_wfi(); /* without a host that ends the program */
    }
}

void eps_mps2_fault(uint32_t exception)
{
    eps_mps2_printf("eps_mps2: unexpected exception %u (2 NMI, 3 HardFault, 4 MemManage, "
                    "5 BusFault, 6 UsageFault, 16+ an interrupt)\n",
                    (unsigned)exception);
    eps_mps2_exit(EPS_MPS2_EXIT_FAULT);
}
