/* "Did you mean": the candidate nearest a mistyped word (trike/io.h), by the optimal string
 * alignment distance (Levenshtein with transpositions: "trial" -> "trail" is one edit). */
#include <stddef.h>
#include <string.h>
#include "trike/io.h"

static int osa_distance(const char *a, const char *b)
{
    enum { MAXL = 64 };
    const int la = (int)strlen(a), lb = (int)strlen(b);
    if (la >= MAXL || lb >= MAXL)
        return MAXL;
    int d[MAXL + 1][MAXL + 1];
    for (int i = 0; i <= la; i++)
        d[i][0] = i;
    for (int j = 0; j <= lb; j++)
        d[0][j] = j;
    for (int i = 1; i <= la; i++)
        for (int j = 1; j <= lb; j++) {
            const int cost = a[i - 1] != b[j - 1];
            int v = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < v) v = d[i][j - 1] + 1;
            if (d[i - 1][j - 1] + cost < v) v = d[i - 1][j - 1] + cost;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] && d[i - 2][j - 2] + 1 < v)
                v = d[i - 2][j - 2] + 1;
            d[i][j] = v;
        }
    return d[la][lb];
}

const char *trike_closest(const char *word, const char *const *cand, int n)
{
    if (!word || !word[0])
        return NULL;
    const int len = (int)strlen(word), limit = len <= 4 ? 1 : len <= 8 ? 2 : 3;
    const char *best = NULL;
    int bd = limit + 1;
    for (int i = 0; (n < 0 ? cand[i] != NULL : i < n); i++) {
        int dist = osa_distance(word, cand[i]);
        if (dist < bd) {
            bd = dist;
            best = cand[i];
        }
    }
    return best;
}
