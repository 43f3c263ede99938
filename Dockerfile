# heavylift server: multi-stage build, runs as an unprivileged user.
# docker run -e HEAVYLIFT_API_TOKEN=... -p 8000:8000 heavylift
# (the server listens on 0.0.0.0 in the container, so it needs a token for writes;
#  set HEAVYLIFT_DATABASE_URL=postgresql+psycopg://... to use PostgreSQL)
FROM python:3.11-slim AS build
WORKDIR /src
COPY pyproject.toml README.md ./
COPY app ./app
RUN pip wheel --no-cache-dir --wheel-dir /wheels .

FROM python:3.11-slim
RUN useradd --create-home --uid 10001 heavylift \
 && mkdir -p /var/lib/heavylift && chown heavylift /var/lib/heavylift
WORKDIR /srv/heavylift
COPY --from=build /wheels /wheels
RUN pip install --no-cache-dir /wheels/*.whl && rm -rf /wheels
COPY data ./data
COPY migrations ./migrations
COPY frontend ./frontend
ENV HEAVYLIFT_DATA_DIR=/srv/heavylift/data \
    HEAVYLIFT_MIGRATIONS_DIR=/srv/heavylift/migrations \
    HEAVYLIFT_FRONTEND_DIR=/srv/heavylift/frontend \
    HEAVYLIFT_DATABASE_URL=sqlite:////var/lib/heavylift/heavylift.db
USER heavylift
EXPOSE 8000
HEALTHCHECK --interval=30s --timeout=5s --start-period=20s \
  CMD python -c "import sys, urllib.request; sys.exit(urllib.request.urlopen('http://127.0.0.1:8000/api/v1/health', timeout=4).status != 200)"
CMD ["heavylift", "serve", "--host", "0.0.0.0", "--port", "8000"]
