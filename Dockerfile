# heavylift: the physics core and CLI (the server arrives with `heavylift serve`).
FROM python:3.11-slim
WORKDIR /srv/heavylift
COPY pyproject.toml README.md ./
COPY app ./app
COPY data ./data
RUN pip install --no-cache-dir .
ENV HEAVYLIFT_DATA_DIR=/srv/heavylift/data
ENTRYPOINT ["heavylift"]
CMD ["reproduce", "table7"]
