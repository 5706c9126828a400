# crosslink's dashboard, following Streamlit's Docker deployment guidance:
# a slim official Python base, pinned requirements, the package installed, a non-root user,
# port 8501, a health check on /_stcore/health, headless, usage statistics off.
FROM python:3.11-slim

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1

WORKDIR /app

COPY requirements.txt ./
RUN pip install --no-cache-dir -r requirements.txt

COPY pyproject.toml README.md ./
COPY crosslink/ crosslink/
RUN pip install --no-cache-dir --no-deps .

COPY app.py ./
COPY pages/ pages/
COPY dashboard/ dashboard/
COPY .streamlit/ .streamlit/

RUN useradd --create-home --uid 10001 crosslink
USER 10001

EXPOSE 8501
HEALTHCHECK --interval=30s --timeout=5s --start-period=30s --retries=3 \
    CMD ["python", "-c", "import sys, urllib.request; sys.exit(urllib.request.urlopen('http://127.0.0.1:8501/_stcore/health', timeout=4).read() != b'ok')"]

ENTRYPOINT ["streamlit", "run", "app.py", "--server.address=0.0.0.0", "--server.port=8501", "--server.headless=true", "--browser.gatherUsageStats=false"]
